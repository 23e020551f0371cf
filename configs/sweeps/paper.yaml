# The paper reproduction (results/, issue 5) as one sweep: TD3 certified (rmpc_rl) and
# unfiltered (rl) at the paper's scale for seeds 1-3, the scenario-B agent (seed 1), every
# seed's best validated and final policies on the paper protocol (387 NGSIM drivers), the
# first seed's on the per-event, scenario and drive-cycle protocols, and the report with
# its figures — what scripts/reproduce_paper.sh does, as one command:
#   ecodrive sweep configs/sweeps/paper.yaml --out runs/sweeps/paper               # sequential, ~1.5 h
#   mpirun -n 2 ecodrive sweep configs/sweeps/paper.yaml --out runs/sweeps/paper   # 2 cores, ~45 min
#   sbatch scripts/slurm_sweep.sbatch configs/sweeps/paper.yaml runs/sweeps/paper  # a cluster
# Rerun the same command after an interruption: finished jobs are skipped, interrupted
# training runs resume from their checkpoints. Tables over the seeds: OUT/aggregate.md.
name: paper
seeds: [1, 2, 3]
train:
  - name: paper_rmpc_rl
    config: ../paper_rmpc_rl.yaml
  - name: paper_rl
    config: ../paper_rl.yaml
  - name: paper_rmpc_rl_b
    config: ../paper_rmpc_rl_b.yaml
    seeds: [1]
evaluate:
  # rmpc_rl / rl: each run's best validated policy; *_final: the actors at the end of training.
  - name: eval_paper
    config: ../eval_paper.yaml
    set: ['eval.controllers=[idm, "idm_c:idm:C", rmpc, rmpc_rl, rl, "rmpc_rl_final:rmpc_rl", "rl_final:rl"]']
    policies:
      rmpc_rl: paper_rmpc_rl/best_policy.pt
      rl: paper_rl/best_policy.pt
      rmpc_rl_final: paper_rmpc_rl/policy.pt
      rl_final: paper_rl/policy.pt
  - name: eval_per_event
    config: ../eval_per_event.yaml
    seeds: [1]
    policies: {rmpc_rl: paper_rmpc_rl/best_policy.pt, rl: paper_rl/best_policy.pt}
  - name: eval_scenarios
    config: ../eval_scenarios.yaml
    seeds: [1]
    policies: {rmpc_rl_B: paper_rmpc_rl_b/best_policy.pt, rmpc_rl_C: paper_rmpc_rl/best_policy.pt}
  - name: eval_drive_cycles
    config: ../eval_drive_cycles.yaml
    seeds: [1]
    set: ['eval.controllers=[idm, rmpc, rmpc_rl]']
    policies: {rmpc_rl: paper_rmpc_rl/best_policy.pt}
report:
  eval: [eval_paper, eval_per_event, eval_drive_cycles]
  scenarios: [eval_scenarios]
  seeds: eval_paper
  runs: [paper_rmpc_rl, paper_rl, paper_rmpc_rl_b]
