# Tiny paper-protocol evaluation for tests and CI (seconds): 3 calibrated drivers, 40 steps,
# N = 10, idm + rmpc, d0 in {0, 3}.
#   ecodrive evaluate configs/quick_eval.yaml --out /tmp/quick_eval
name: quick_eval
seed: 1
world:
  scenario: C
  episode_steps: 40
mpc:
  horizon: 10
  threads: 1
eval:
  protocol: paper
  controllers: [idm, rmpc]
  max_cases: 3
  episode_steps: 40
  standstill_distances: [0.0, 3.0]
  transient_s: 5.0
  threads: 2
  trajectory_time_headways: [1.2]
