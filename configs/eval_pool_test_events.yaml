# Pool policies behind the held-out NGSIM TEST events (issue 10): the per-event protocol on
# the events with event_id mod 5 == 4 only (80 events; the training pool uses mod 5 in
# {0, 1, 2}, policy selection mod 5 == 3), each with its own recorded leader and the IDM T
# calibrated to its own follower. The certifier uses the min_intervention objective as in
# training; idm_c is a human (IDM, T = world.idm.time_headway) in the CAV slot. summary.md
# reports the whole episode and the steady state (after transient_s = 10 s) side by side.
#   ecodrive evaluate configs/eval_pool_test_events.yaml --out results/eval_pool_s1/test_events \
#     --policy rmpc_rl=results/policies/pool_rmpc_rl_s1.best.pt --policy rl=results/policies/pool_rl_s1.best.pt
name: eval_pool_test_events
seed: 1
world:
  scenario: C
mpc:
  horizon: 50
  objective: min_intervention
eval:
  protocol: per_event
  event_split:
    modulus: 5
    residues: [4]
  controllers: ["idm", "idm_c:idm:C", "rmpc", "rmpc_rl", "rl"]
  calibration_file: ngsim_i80_events/events.csv
  episode_steps: 0
  gap_pc: 15.0
  standstill_distances: [3.0]
  transient_s: 10.0
  seed: 2000
  trajectory_time_headways: [1.2]
