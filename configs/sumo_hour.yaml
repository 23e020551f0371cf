# SUMO co-simulation benchmark (benchmarks/cosim_hour.sh): one hour of traffic on a 3 km
# 2-lane highway with an on-ramp, > 100 vehicles at once, 15 % certified CAVs (rmpc).
name: sumo_hour
world:
  scenario: C
mpc:
  # SUMO's humans brake at up to 4.5 m/s^2 with no preview: keep every state brake-savable
  # (lib/safety/README.md "Brake-savability row").
  brake_savable: true
  horizon: 50
  threads: 1
cosim:
  # libsumo clamps the gap to a leader on a junction's internal lane at minGap (2.5 m):
  # measured along the lanes instead (results/traffic/collisions/README.md; runs before
  # this line, whose config.yaml lacks the key, keep libsumo's reading)
  exact_junction_gaps: true
  scenario: traffic
  controllers: [rmpc]
  duration_s: 3600
  seed: 1
  main_flow: 2800
  ramp_flow: 500
  cav_penetration: 0.15
  network:
    main_length: 1500
    ramp_length: 300
    merge_length: 250
    out_length: 1500
