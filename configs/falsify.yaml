# Falsification of the default (safe) formulation with the brake-savability invariant on
# (lib/falsify/README.md, issue 21 item 4): every predictor, both d0, both measurement-error
# modes at the vertices, rmpc and the adversarial (worst-RL) controllers; add rmpc_rl with
# --set 'falsify.controllers=[rmpc, rmpc_rl, adversarial_max, adversarial_random]' --policy P.
#   ecodrive falsify configs/falsify.yaml --out /tmp/falsify_on   (30000 candidates, a few minutes)
# Negative control (the invariant off): --set mpc.brake_savable=false
# Negative control (a leader beyond the bound): --set falsify.leader_decel_extra=0.5
name: falsify
seed: 1
mpc:
  brake_savable: true
  backup: brake
  threads: 1
falsify:
  controllers: [rmpc, adversarial_max, adversarial_random]
  predictors: [constant_speed, constant_accel, noisy_truth]
  standstill_distances: [0.0, 3.0]
  noise: [measurement_optimistic, measurement_vertices]
  families: [stop_and_go, oscillation, hard_stop, random_piecewise]
  leader_accel_max: 2.5
  leader_decel_extra: 0.0
  speed_max: 35.0
  duration: 60.0
  random_candidates: 24000
  improvement_steps: 3000
  seed: 1
