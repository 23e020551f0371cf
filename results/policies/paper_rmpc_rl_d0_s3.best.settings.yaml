# The settings this policy was trained with (issue 24 item 3). evaluate, simulate and cosim refuse a run
# whose settings differ unless given --allow-policy-mismatch. predictor: world.disturbance.predictor
# (cosim.predictor in SUMO).
train.algorithm: rmpc_rl
mpc.objective: paper
mpc.r_l: 50
mpc.intervention_regularizer: 0.001
mpc.horizon: 50
mpc.disturbance_bound: 0.3
mpc.x1_min: -2
mpc.x2_min: -5
mpc.x2_max: 5
mpc.x2_max_hard: true
mpc.u_min: -3
mpc.u_max: 3
mpc.terminal_set: nominal
mpc.backup: linear_feedback
mpc.brake_savable: false
predictor: noisy_truth
world.scenario: C
world.dynamics.tau: 0.5
world.dynamics.headway: 0.5
