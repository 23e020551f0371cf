# Tiny drive-cycle evaluation for tests and CI: the first 60 s of NYCC at T = 1.2 s, d0 in {0, 3}.
#   ecodrive evaluate configs/quick_eval_cycles.yaml --out /tmp/quick_eval_cycles
name: quick_eval_cycles
seed: 1
mpc:
  horizon: 10
eval:
  protocol: leaders
  controllers: [idm, rmpc]
  leader_files: [drive_cycles/nycc.csv]
  leader_time_headways: [1.2]
  leader_window_length: 60.0
  episode_steps: 0
  standstill_distances: [0.0, 3.0]
  transient_s: 5.0
