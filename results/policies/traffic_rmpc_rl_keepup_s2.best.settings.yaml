# The settings this policy was trained with (issue 24 item 3). evaluate, simulate and cosim refuse a run
# whose settings differ unless given --allow-policy-mismatch. predictor: world.disturbance.predictor
# (cosim.predictor in SUMO).
train.algorithm: rmpc_rl
mpc.objective: min_intervention
mpc.r_l: 50
mpc.intervention_regularizer: 0.001
mpc.horizon: 50
mpc.disturbance_bound: 0.3
mpc.x1_min: -2
mpc.x2_min: -5
mpc.x2_max: 5
mpc.x2_max_hard: false
mpc.u_min: -3
mpc.u_max: 3
mpc.terminal_set: robust
mpc.backup: brake
mpc.brake_savable: true
predictor: constant_speed
world.scenario: C
world.dynamics.tau: 0.5
world.dynamics.headway: 0.5
controllers.policy_keep_up.enabled: true
controllers.policy_keep_up.time_gap_max: 2.5
controllers.policy_keep_up.standstill_gap: 3
controllers.policy_keep_up.catch_up_speed: 1
controllers.policy_keep_up.catch_up_distance: 23
controllers.policy_keep_up.response_time: 2
