#!/bin/bash
# The SUMO highway matrix of issue 24: main flow {2000, 2400, 2800} veh/h x CAV penetration
# {0.1, 0.3} x cosim.seed {1, 2, 3} (the evaluation seeds, never used in training or policy
# selection), each with the same controllers, into OUT/q<flow>_p<pen>_s<seed>/.
#   scripts/traffic_sumo_matrix.sh OUT ECODRIVE 'cosim.controllers=[idm, rmpc, "s1:rmpc_rl"]' \
#       --policy s1=results/policies/traffic_rmpc_rl_s1.best.pt [more --set / --policy ...]
# then: /usr/bin/python3 scripts/traffic_sumo_table.py OUT
set -euo pipefail
if [ $# -lt 3 ]; then sed -n 2,7p "$0"; exit 2; fi
OUT=$1; ECODRIVE=$2; CONTROLLERS=$3; shift 3
mkdir -p "$OUT"
for flow in 2000 2400 2800; do
  for pen in 0.1 0.3; do
    for seed in 1 2 3; do
      dir="$OUT/q${flow}_p${pen}_s${seed}"
      if [ -f "$dir/traffic.csv" ]; then continue; fi  # resumable: a finished cell is kept
      "$ECODRIVE" cosim configs/sumo_highway.yaml --out "$dir" --set "$CONTROLLERS" \
        --set cosim.main_flow=$flow --set cosim.cav_penetration=$pen --set cosim.seed=$seed "$@" > "$dir.log" 2>&1 \
        || { echo "failed: $dir (see $dir.log)" >&2; exit 1; }
      echo "$dir"
    done
  done
done
