# Driving behaviours (paper §V-C): scenario A (no CAV, the HDV follows the PV: `idm`),
# B (CAV optimises its own energy: policy trained with configs/paper_rmpc_rl_b.yaml) and
# C (CAV + HDV energy: configs/paper_rmpc_rl.yaml), on the paper protocol's cases.
# HDV energy distributions per scenario come from cases.csv (hdv_kj_per_km).
#   ecodrive evaluate configs/eval_scenarios.yaml --out results/eval_scenarios \
#     --policy rmpc_rl_B=runs/paper_rmpc_rl_b_s1/policy.pt --policy rmpc_rl_C=runs/paper_rmpc_rl_s1/policy.pt
name: eval_scenarios
seed: 1
world:
  scenario: C
  episode_steps: 300
mpc:
  horizon: 50
eval:
  protocol: paper
  controllers: ["idm", "rmpc_rl_B:rmpc_rl:B", "rmpc_rl_C:rmpc_rl:C"]
  episode_steps: 300
  gap_pc: 15.0
  standstill_distances: [3.0]
  seed: 1000
  trajectory_time_headways: [1.2]
