#!/usr/bin/env bash
# One hour of simulated SUMO traffic with certified CAVs (issue 12 target: >= 100 vehicles,
# >= 10 of them certified CAVs, <= 2 minutes on the 2-core machine).
#
#   benchmarks/cosim_hour.sh [CONTROLLER=rmpc] [BUILD=build]
#
# Runs configs/sumo_hour.yaml (3.25 km 2-lane highway with an on-ramp, 2800 + 500 veh/h, 15 %
# CAVs) with every CAV driven by CONTROLLER (rmpc_rl uses the committed policy). Prints the
# run's wall and CPU time (timing.csv: the whole run, and the part inside SUMO's steps) and
# the traffic figures that show the targets were met (traffic.csv: vehicles at once, CAVs at
# once, inserted). CPU time is the figure to compare on a machine shared with other work.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
controller=${1:-rmpc} build=${2:-$root/build}
E=$build/bin/ecodrive
export OPENBLAS_NUM_THREADS=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(cosim "$root/configs/sumo_hour.yaml" --set "cosim.controllers=[$controller]" --out "$work/out")
[[ $controller == rmpc_rl || $controller == rl ]] &&
  args+=(--policy "$controller=$root/results/policies/paper_${controller}_s1.best.pt")
t0=$(date +%s.%N)
"$E" "${args[@]}" > "$work/stdout.txt" 2> "$work/stderr.txt"
t1=$(date +%s.%N)
echo "cosim_hour ($controller): process wall $(echo "$t1 - $t0" | bc) s"
echo "timing.csv:"; cat "$work/out/timing.csv"
echo "traffic.csv:"; cat "$work/out/traffic.csv"
/usr/bin/python3 - "$work/out" <<'PY'
import csv, sys
d = sys.argv[1]
t = next(csv.DictReader(open(d + "/traffic.csv")))
m = next(csv.DictReader(open(d + "/timing.csv")))
cases = list(csv.DictReader(open(d + "/cases.csv")))
col = sum(int(c["collisions"]) for c in cases)
print(f"simulated {float(m['simulated_s']):.0f} s: {t['inserted']} vehicles ({t['max_vehicles']} at once), "
      f"{t['cavs']} CAVs ({t['max_cavs']} at once); CAV collisions {col}; "
      f"wall {float(m['wall_s']):.1f} s, CPU {float(m['cpu_s']):.1f} s (SUMO {float(m['sumo_wall_s']):.1f} s wall)")
ok = int(t["max_vehicles"]) >= 100 and int(t["max_cavs"]) >= 10 and float(m["simulated_s"]) >= 3600
print("targets (>= 100 vehicles and >= 10 CAVs at once, 1 h):", "met" if ok else "NOT met")
PY
