# Per-event protocol (beyond the paper): every NGSIM I-80 event with its own recorded leader
# (15–50 s) and the IDM T calibrated to its own follower, T in [0.5, 3] s. Short events make
# kJ/km sensitive to the start from s_pc = 15 m: summary.md reports the mean without the
# first transient_s seconds beside the whole-episode figure.
#   ecodrive evaluate configs/eval_per_event.yaml --out results/eval_per_event \
#     --policy rmpc_rl=runs/paper_rmpc_rl_s1/policy.pt --policy rl=runs/paper_rl_s1/policy.pt
name: eval_per_event
seed: 1
world:
  scenario: C
mpc:
  horizon: 50
eval:
  protocol: per_event
  controllers: [idm, rmpc, rmpc_rl, rl]
  calibration_file: ngsim_i80_events/events.csv
  episode_steps: 0
  gap_pc: 15.0
  standstill_distances: [3.0]
  transient_s: 10.0
  seed: 2000
  trajectory_time_headways: [1.2]
