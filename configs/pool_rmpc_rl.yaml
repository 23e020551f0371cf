# RMPC-certified TD3 over a leader pool (issue 10), minimal-intervention certification.
# Training leaders (150 s each, drawn uniformly per episode; 79 profiles on ../shared/data):
#   - NGSIM I-80 events of the TRAIN split: event_id mod 5 in {0, 1, 2} (243 events, stitched
#     in file order into 40 profiles); validation split: mod 5 == 3 (policy selection below);
#     test split: mod 5 == 4 (configs/eval_pool_test_events.yaml only, never used here);
#   - drive cycles UDDS, HWFET, LA92 cut into consecutive 150 s pieces (23); NYCC and US06 are
#     held out (evaluation only);
#   - 8 synthetic leaders of 300 s (16 pieces; seeded from `seed`).
# The split depends on the event id only, so it applies unchanged to other data of this layout.
# Certification: the safe formulation (built-in defaults, lib/safety/README.md) with
# mpc.objective = min_intervention, i.e. the applied u_s stays at the RL action u_L whenever
# the constraints allow. Everything else as configs/paper_rmpc_rl.yaml, except two choices
# measured in results/eval_pool_s3 (seed 1, 5000 episodes, chosen on the validation split):
#   - world.reward.energy_clip 10 (paper: 1): with the paper's clip of r_c at 60 kW the pool
#     policies learned accelerate/brake cycles (validation 1693 kJ/km with u_s vs 1135 here);
#   - train.stored_action u_s: the replay buffer holds the applied input (u_L under this clip:
#     validation 1167 kJ/km and 3x the intervention behind the drive cycles).
#   - train.validation.metric holistic_kj_per_km_steady (results/eval_pool_s4): the policy is
#     chosen by kJ/km after the first 10 s of each validation window, the evaluation's
#     steady-state definition, not by the whole window (which also rewards the start from
#     s_pc(0) = 20 m); max_mean_gap_pc 21 m (the r_t threshold 2.5 s at the validation
#     leaders' mean speed, 8.4 m/s) keeps a policy that saves energy by dropping back from
#     the leader from being chosen (it never binds for this config: gaps 10-18 m; with 50 m
#     the unfiltered pool_rl arm chose a policy 37 m behind, results/eval_pool_s4/README.md).
#   ecodrive train configs/pool_rmpc_rl.yaml --out runs/pool_rmpc_rl_s1   (seed 2: --set seed=2 --out runs/pool_rmpc_rl_s2)
name: pool_rmpc_rl
seed: 1
world:
  scenario: C
  episode_steps: 300
  reward:
    energy_clip: 10.0
  leader:
    source: pool
    pool_files:
      - ngsim_i80_events/events.csv
      - drive_cycles/udds.csv
      - drive_cycles/hwfet.csv
      - drive_cycles/la92.csv
    split:
      modulus: 5
      residues: [0, 1, 2]
    pool_synthetic: 8
    synthetic:
      duration: 300.0
    stitch_blend: 5.0
    window_start: 0.0
    window_length: 150.0
mpc:
  horizon: 50
  threads: 1
  r_l: 50.0
  objective: min_intervention
  intervention_regularizer: 1.0e-3
td3:
  replay_capacity: 20000
  gamma: 0.9
  batch_size: 16
  actor_lr: 1.0e-5
  critic_lr: 2.0e-5
  target_rate: 0.005
  policy_delay: 2
  exploration_initial: 1.0
  exploration_decay: 0.9992
  # The paper's Table: target policy noise 0.1, clip 0.1, applied here in m/s² (not scaled by
  # action_max = 3 as Fujimoto's reference code would; see /work/notes/issue-10.md).
  target_noise: 0.1
  target_noise_clip: 0.1
train:
  algorithm: rmpc_rl
  episodes: 5000
  num_envs: 1
  stored_action: u_s
  checkpoint:
    every_episodes: 100
    keep: 3
  # The best policy is chosen behind the NGSIM VALIDATION split (event_id mod 5 == 3; 12
  # stitched 150 s profiles x 3 drivers each), never the test split.
  validation:
    every_episodes: 50
    cases: 36
    metric: holistic_kj_per_km_steady
    transient_s: 10.0
    max_mean_gap_pc: 21.0
    start_episode: 2500
    keep_policies: true
    own_leader: true
    leader:
      source: pool
      pool_files: [ngsim_i80_events/events.csv]
      split:
        modulus: 5
        residues: [3]
      stitch_blend: 5.0
      window_length: 150.0
