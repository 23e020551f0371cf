# Pool policies behind every EPA drive cycle (UDDS, HWFET, LA92 were in the training pool,
# NYCC and US06 are held out) and the NGSIM platoon leaders (never trained on), each whole
# profile x T in {0.5, 1.2, 2, 3} s, at d0 = 3 m, with the min_intervention objective as in
# training; idm_c is a human (IDM) in the CAV slot.
#   ecodrive evaluate configs/eval_pool_leaders.yaml --out results/eval_pool_s1/leaders \
#     --policy rmpc_rl=results/policies/pool_rmpc_rl_s1.best.pt --policy rl=results/policies/pool_rl_s1.best.pt
name: eval_pool_leaders
seed: 1
world:
  scenario: C
mpc:
  horizon: 50
  objective: min_intervention
eval:
  protocol: leaders
  controllers: ["idm", "idm_c:idm:C", "rmpc", "rmpc_rl", "rl"]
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
  standstill_distances: [3.0]
  transient_s: 10.0
  seed: 3000
  trajectory_time_headways: [1.2]
