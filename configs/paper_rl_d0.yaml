# configs/paper_rl.yaml with the paper's standstill distance d0 = 0
# (world.dynamics.standstill_distance = 0, SPEC §2); every other key is identical (the YAML
# loader has no includes, so this is a full copy: keep it in step with paper_rl.yaml).
# It trains the unfiltered baseline for the "d0 = 0 (paper's spacing)" row of configs/eval_paper.yaml.
#   ecodrive train configs/paper_rl_d0.yaml --out runs/paper_rl_d0_s1   (seed 2: --set seed=2)
name: paper_rl_d0
seed: 1
world:
  disturbance:
    # The paper's preview (SPEC §3): the recorded leader's own future accelerations plus
    # noise. The built-in default is a predictor a CAV can run (constant_speed).
    predictor: noisy_truth
  scenario: C
  dynamics:
    standstill_distance: 0.0   # the paper's d0 (the only difference)
  episode_steps: 300
  leader:
    # The paper trains behind one fixed 150 s NGSIM profile and evaluates behind the same
    # one: the leaders of NGSIM I-80 events 156, 370, 66, 293 stitched, first 150 s (the
    # same profile as eval.leader of configs/eval_paper.yaml).
    source: ngsim_events
    ids: [156, 370, 66, 293]
    stitch: true
    stitch_blend: 5.0
    window_start: 0.0
    window_length: 150.0
  reward:
    collision_penalty: -500.0
mpc:
  # Unused by the unfiltered agent; pinned so that its resolved config matches the
  # paper_rmpc_rl runs. The paper's certification formulation (SPEC §9; lib/safety/README.md). The built-in
  # defaults are the safe formulation (brake-savability invariant, realizable predictor).
  x2_max_hard: true
  terminal_set: nominal
  stop_aware: false
  preview_memory: false
  backup: linear_feedback
  brake_savable: false
  respect_speed_limit: false
  shift_warm_start: true   # the solver path of 48c5bb6 (same optimum, other rounding)
td3:
  replay_capacity: 20000
  gamma: 0.9
  batch_size: 16
  actor_lr: 1.0e-5
  critic_lr: 5.0e-5
  target_rate: 0.005
  policy_delay: 2
  exploration_initial: 1.0
  exploration_decay: 0.9992
  target_noise: 0.1
  target_noise_clip: 0.1
train:
  algorithm: rl
  episodes: 5000
  # E = 1 is the paper's loop exactly (act -> certify -> store -> update per transition);
  # train_pipeline_benchmark measures ~0.43 ms per certified transition here (~11 min
  # for the 1.5 M transitions). Run a second seed or the rl baseline on the other core.
  num_envs: 1
  checkpoint:
    every_episodes: 100
    keep: 3
  # Validate the deterministic policy every 50 episodes on the 100 training drivers (training
  # leader and start, fixed disturbances; ~0.5 s each) and keep the most economical one (mean
  # holistic kJ/km) as RUN_DIR/best_policy.pt: TD3 keeps drifting after convergence (the r_t
  # cliff at TG = 2.5 s), so the final actor can be worse than an earlier one. Not the return:
  # its r_t term ranks close, energy-hungry following first (seed 3's final policy had the best
  # validation return at 1129 kJ/km, against ~1085 before). Only the second half of training
  # competes (exploration std < 0.14 m/s^2; earlier policies still explore and some save energy
  # by lagging). A validation with a collision or violation never wins. No evaluation case is used.
  validation:
    every_episodes: 50
    cases: 0
    metric: holistic_kj_per_km
    start_episode: 2500
    keep_policies: true   # every validated policy in RUN_DIR/validated/ (runs/ is not committed)
