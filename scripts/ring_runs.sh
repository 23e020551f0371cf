#!/usr/bin/env bash
# The ring-road runs of results/ring/README.md (issue 25): for each seed, the all-human ring
# (cosim.ring.cavs=0), FollowerStopper at several command speeds U, the PI controller with
# saturation, rmpc and rmpc_rl with committed policies, all from configs/sumo_ring.yaml.
#   scripts/ring_runs.sh OUT SEED [SEED ...]     (ECODRIVE=build/bin/ecodrive by default)
# Writes OUT/s<seed>_<run>/ (ecodrive cosim output directories). ~1 min per seed on one core.
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: scripts/ring_runs.sh OUT SEED [SEED ...]" >&2; exit 2; }
out="$1"; shift
E="${ECODRIVE:-build/bin/ecodrive}"
cfg=configs/sumo_ring.yaml
us=(1.5 2.0 2.5 3.0 4.0)
for seed in "$@"; do
  run() { local name="$1"; shift; nice "$E" cosim "$cfg" --set cosim.seed="$seed" "$@" --out "$out/s${seed}_$name" > /dev/null; }
  run all_human --set cosim.ring.cavs=0 --set 'cosim.controllers=[all_human:idm]'
  for u in "${us[@]}"; do
    run "fs_U$u" --set controllers.follower_stopper.command_speed="$u" \
      --set "cosim.controllers=[follower_stopper, rmpc_follower_stopper]"
  done
  run controllers --set 'cosim.controllers=[pi_saturation, rmpc_pi_saturation, rmpc, rmpc_rl, rmpc_rl_pool:rmpc_rl]' \
    --policy rmpc_rl=results/policies/paper_rmpc_rl_s1.best.pt \
    --policy rmpc_rl_pool=results/policies/pool_rmpc_rl_s1.best.pt
done
