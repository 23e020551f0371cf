# A tiny training run for tests and CI (seconds): 8 episodes x 40 steps, 2 envs, N = 10.
#   ecodrive train configs/quick_train.yaml --out /tmp/quick_run
name: quick_train
seed: 7
world:
  scenario: C
  episode_steps: 40
mpc:
  horizon: 10
  threads: 1
td3:
  replay_capacity: 500
  batch_size: 16
  warmup_transitions: 16
  hidden: [32, 16]
train:
  algorithm: rmpc_rl
  episodes: 8
  num_envs: 2
  checkpoint:
    every_episodes: 2
    keep: 2
  validation:   # best_policy.pt from 5 training drivers every 4 episodes (as the paper configs)
    every_episodes: 4
    cases: 5
    metric: holistic_kj_per_km
