# RMPC-certified TD3 (paper §IV-V): 5000 episodes x 300 steps, every action certified by
# the tube MPC (N = 50). Paper values everywhere except the standstill distance d0
# (world.dynamics.standstill_distance, SPEC §2; set it to 0 to reproduce the paper's hole).
#   ecodrive train configs/paper_rmpc_rl.yaml --out runs/paper_rmpc_rl
name: paper_rmpc_rl
seed: 1
world:
  scenario: C
  episode_steps: 300
mpc:
  horizon: 50
  r_l: 50.0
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
  target_noise: 0.1
  target_noise_clip: 0.1
train:
  algorithm: rmpc_rl
  episodes: 5000
  num_envs: 8
  stored_action: u_L
  checkpoint:
    every_episodes: 100
    keep: 3
