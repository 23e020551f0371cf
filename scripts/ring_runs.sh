#!/usr/bin/env bash
# The ring-road runs of results/ring/README.md (issue 25): for each seed, the all-human ring
# (cosim.ring.cavs=0), FollowerStopper at several command speeds U, the PI controller with
# saturation, rmpc and rmpc_rl with committed policies (rmpc_rl: paper_rmpc_rl_s1, the policy of
# results/cosim_*; rmpc_rl_pool: pool_rmpc_rl_s1), all from configs/sumo_ring.yaml, then the
# certified ones under mpc.objective=min_intervention (labels *_mi).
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
# The certified controllers again under the minimal-intervention certifier (u_s as close to
# u_L as the certificate allows); FollowerStopper at U = 2 m/s, its best U on tuning seed 101.
for seed in "$@"; do
  nice "$E" cosim "$cfg" --set cosim.seed="$seed" --set mpc.objective=min_intervention \
    --set controllers.follower_stopper.command_speed=2.0 \
    --set 'cosim.controllers=[rmpc_follower_stopper_mi:rmpc_follower_stopper, rmpc_pi_saturation_mi:rmpc_pi_saturation, rmpc_rl_mi:rmpc_rl, rmpc_rl_pool_mi:rmpc_rl]' \
    --policy rmpc_rl_mi=results/policies/paper_rmpc_rl_s1.best.pt \
    --policy rmpc_rl_pool_mi=results/policies/pool_rmpc_rl_s1.best.pt --out "$out/s${seed}_min_intervention" > /dev/null
done
