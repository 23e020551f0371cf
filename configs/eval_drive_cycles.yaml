# The same evaluation behind the EPA drive cycles and the NGSIM platoon leaders (leaders
# protocol: every profile x T in {0.5, 1.2, 2, 3} s), each at the paper's d0 = 0 and the safe
# d0 = 3 m. The stop-and-go cycles (NYCC, LA92, UDDS) show the paper formulation's low-speed
# hole: collisions (gap <= 0) without any constraint violation at d0 = 0.
#   ecodrive evaluate configs/eval_drive_cycles.yaml --out results/eval_drive_cycles
name: eval_drive_cycles
seed: 1
world:
  scenario: C
mpc:
  horizon: 50
eval:
  protocol: leaders
  controllers: [idm, rmpc]
  leader_files:
    - drive_cycles/nycc.csv
    - drive_cycles/la92.csv
    - drive_cycles/udds.csv
    - drive_cycles/hwfet.csv
    - drive_cycles/us06.csv
    - ngsim_i80_platoons/platoons.csv
  leader_time_headways: [0.5, 1.2, 2.0, 3.0]
  episode_steps: 0
  gap_pc: 15.0
  standstill_distances: [0.0, 3.0]
  seed: 3000
  trajectory_time_headways: [1.2]
