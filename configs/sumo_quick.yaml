# SUMO co-simulation, short traffic run (tests, CI; seconds): 4 minutes of a 2-lane highway
# with an on-ramp whose acceleration lane ends, 2000 veh/h on the main road of which 20 % are
# ecodrive CAVs, 500 veh/h from the ramp.
#   ecodrive cosim configs/sumo_quick.yaml --out /tmp/sumo_quick
name: sumo_quick
world:
  scenario: C
mpc:
  # SUMO's humans brake at up to 4.5 m/s^2 with no preview: keep every state brake-savable
  # (lib/safety/README.md "Brake-savability row").
  brake_savable: true
  horizon: 20
  threads: 1
cosim:
  # libsumo clamps the gap to a leader on a junction's internal lane at minGap (2.5 m):
  # measured along the lanes instead (results/traffic/collisions/README.md; runs before
  # this line, whose config.yaml lacks the key, keep libsumo's reading)
  exact_junction_gaps: true
  scenario: traffic
  controllers: [idm, rmpc]
  duration_s: 240
  seed: 1
  main_flow: 2000
  ramp_flow: 500
  cav_penetration: 0.2
  network:
    main_length: 600
    ramp_length: 200
    merge_length: 200
    out_length: 600
