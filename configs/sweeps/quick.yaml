# A tiny sweep for tests and CI (seconds): the certified and the unfiltered agent of
# configs/quick_train.yaml at 4 episodes x 2 seeds, each seed's final policies evaluated on
# configs/quick_eval.yaml, tables over the seeds (no report: that needs matplotlib).
#   ecodrive sweep configs/sweeps/quick.yaml --out /tmp/quick_sweep
#   mpirun -n 2 ecodrive sweep configs/sweeps/quick.yaml --out /tmp/quick_sweep
name: quick
seeds: [1, 2]
train:
  - name: rmpc_rl
    config: ../quick_train.yaml
    set: ["train.episodes=4", "train.validation.every_episodes=0"]
  - name: rl
    config: ../quick_train.yaml
    set: ["train.algorithm=rl", "train.episodes=4", "train.validation.every_episodes=0"]
evaluate:
  - name: eval
    config: ../quick_eval.yaml
    set: ["eval.controllers=[rmpc, rmpc_rl, rl]", "eval.threads=1"]
    policies:
      rmpc_rl: rmpc_rl/policy.pt
      rl: rl/policy.pt
  - name: baseline        # no policies: runs once
    config: ../quick_eval.yaml
    set: ["eval.controllers=[idm, rmpc]", "eval.threads=1"]
