# SUMO co-simulation, scripted cut-in (tests, CI; ~1 s per controller): a leader, the CAV and a
# human follower in the left lane at 20 m/s; at t = 20 s an intruder from the right lane is
# put 6 m in front of the CAV, 2 m/s slower. x1 = 6 - 0.5 v_c - d0 < x1_min: no input in U
# can certify the state, so the certified controllers must apply the brake backup.
#   ecodrive cosim configs/sumo_cut_in.yaml --out /tmp/sumo_cut_in
name: sumo_cut_in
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
  scenario: scripted_cut_in
  controllers: [idm, rmpc]
  duration_s: 40
  scripted_cut_in:
    time_s: 20
    gap_m: 6
    speed_delta: 2
    speed: 20
