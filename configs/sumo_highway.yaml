# SUMO co-simulation, the results/cosim_* runs: 20 minutes of traffic on a 2-lane highway
# (1 km, a 250 m acceleration lane for the on-ramp that ends, 1.2 km after it), the committed
# certified policy against rmpc and idm. Penetration and demand are set per run with --set
# (see results/README.md "SUMO co-simulation").
#   ecodrive cosim configs/sumo_highway.yaml --policy rmpc_rl=results/policies/paper_rmpc_rl_s1.best.pt --out runs/cosim
name: sumo_highway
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
  controllers: [idm, rmpc, rmpc_rl]
  duration_s: 1200
  seed: 1
  main_flow: 2400
  ramp_flow: 500
  cav_penetration: 0.1
  network:
    main_length: 1000
    ramp_length: 300
    merge_length: 250
    out_length: 1200
