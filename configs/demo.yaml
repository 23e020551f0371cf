# The README's main job: a short RMPC-certified TD3 training run on the embedded, seeded
# synthetic leader (no data needed), about a minute on 2 cores. Paper values everywhere
# but the length (200 episodes instead of 5000) and E = 4 environments stepped together.
#   ecodrive train configs/demo.yaml --out runs/demo
# The full embedded default is `ecodrive train --out runs/default` (5000 episodes).
name: demo
seed: 1
world:
  scenario: C
  episode_steps: 300
  leader:
    source: synthetic
    pool_size: 8
train:
  algorithm: rmpc_rl
  episodes: 200
  num_envs: 4
  checkpoint:
    every_episodes: 50
    keep: 2
