# Unfiltered TD3 over the same leader pool as configs/pool_rmpc_rl.yaml (issue 10), the baseline.
# Training leaders (150 s each, drawn uniformly per episode; 79 profiles on ../shared/data):
#   - NGSIM I-80 events of the TRAIN split: event_id mod 5 in {0, 1, 2} (243 events, stitched
#     in file order into 40 profiles); validation split: mod 5 == 3 (policy selection below);
#     test split: mod 5 == 4 (configs/eval_pool_test_events.yaml only, never used here);
#   - drive cycles UDDS, HWFET, LA92 cut into consecutive 150 s pieces (23); NYCC and US06 are
#     held out (evaluation only);
#   - 8 synthetic leaders of 300 s (16 pieces; seeded from `seed`).
# The split depends on the event id only, so it applies unchanged to other data of this layout.
# No certification (train.algorithm rl; the mpc keys are unused); critic_lr and the
# collision penalty as configs/paper_rl.yaml.
#   ecodrive train configs/pool_rl.yaml --out runs/pool_rl_s1
name: pool_rl
seed: 1
world:
  scenario: C
  episode_steps: 300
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
  reward:
    collision_penalty: -500.0
    energy_clip: 10.0  # as configs/pool_rmpc_rl.yaml (paper: 1)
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
  critic_lr: 5.0e-5
  target_rate: 0.005
  policy_delay: 2
  exploration_initial: 1.0
  exploration_decay: 0.9992
  # The paper's Table: target policy noise 0.1, clip 0.1, applied here in m/s² (not scaled by
  # action_max = 3 as Fujimoto's reference code would; see /work/notes/issue-10.md).
  target_noise: 0.1
  target_noise_clip: 0.1
train:
  algorithm: rl
  episodes: 5000
  num_envs: 1
  checkpoint:
    every_episodes: 100
    keep: 3
  # The best policy is chosen behind the NGSIM VALIDATION split (event_id mod 5 == 3; 12
  # stitched 150 s profiles x 3 drivers each), never the test split.
  validation:
    every_episodes: 50
    cases: 36
    metric: holistic_kj_per_km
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
