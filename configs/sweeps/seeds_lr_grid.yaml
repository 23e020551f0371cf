# A config sweep: the certified agent at three actor learning rates x five seeds, each run's
# best validated policy on the paper protocol (the tables over the seeds then show which
# learning rate is better beyond seed noise). 15 paper-scale runs: meant for a cluster.
#   mpirun -n 15 ecodrive sweep configs/sweeps/seeds_lr_grid.yaml --out runs/sweeps/lr_grid
name: seeds_lr_grid
seeds: [1, 2, 3, 4, 5]
train:
  - name: rmpc_rl
    config: ../paper_rmpc_rl.yaml
    grid:
      td3.actor_lr: [5.0e-6, 1.0e-5, 2.0e-5]
evaluate:
  - name: paper_lr5e-6
    config: ../eval_paper.yaml
    set: ['eval.controllers=[rmpc, rmpc_rl]']
    policies: {rmpc_rl: rmpc_rl__td3.actor_lr=5.0e-6/best_policy.pt}
  - name: paper_lr1e-5
    config: ../eval_paper.yaml
    set: ['eval.controllers=[rmpc, rmpc_rl]']
    policies: {rmpc_rl: rmpc_rl__td3.actor_lr=1.0e-5/best_policy.pt}
  - name: paper_lr2e-5
    config: ../eval_paper.yaml
    set: ['eval.controllers=[rmpc, rmpc_rl]']
    policies: {rmpc_rl: rmpc_rl__td3.actor_lr=2.0e-5/best_policy.pt}
