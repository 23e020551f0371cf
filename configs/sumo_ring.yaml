# SUMO ring road (issue 25; Sugiyama et al. 2008, Stern et al. 2018): 22 vehicles on a 230 m
# single-lane ring, one of them a CAV. The humans are SUMO's IDM with Gaussian acceleration
# noise (sigma fixed here before any tuning of the CAV); every vehicle drives as a human for
# the warm-up, while the stop-and-go waves form, then the CAV switches to the controller.
#   ecodrive cosim configs/sumo_ring.yaml --policy rmpc_rl=results/policies/pool_rmpc_rl_s1.best.pt --out runs/ring
# The all-human ring: --set cosim.ring.cavs=0 (results/ring/README.md).
name: sumo_ring
world:
  scenario: C
mpc:
  # Keep every state brake-savable (lib/safety/README.md "Brake-savability row").
  brake_savable: true
  horizon: 50
  threads: 1
controllers:
  follower_stopper:
    command_speed: 4.0
cosim:
  # libsumo clamps the gap to a leader on a junction's internal lane at minGap (2.5 m):
  # measured along the lanes instead (results/traffic/collisions/README.md; runs before
  # this line, whose config.yaml lacks the key, keep libsumo's reading)
  exact_junction_gaps: true
  scenario: ring
  controllers: [follower_stopper, pi_saturation, rmpc, rmpc_rl]
  duration_s: 900
  seed: 1
  human:
    car_follow_model: IDM
    accel: 1.0
    decel: 4.5
    sigma: 0
    tau: 1.0
    min_gap: 2.0
    length: 5.0
    speed_dev: 0
  cav_length: 5.0
  ring:
    length_m: 230
    vehicles: 22
    cavs: 1
    speed_limit: 30
    accel_noise: 0.3
    warmup_s: 300
    measure_after_s: 60
    braking_decel: 1.0
    trajectory_period_s: 1.0
