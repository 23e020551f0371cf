#!/usr/bin/env bash
# Wall time of a sharded evaluation, 1 rank x 1 thread against K ranks x 1 thread (issue 14
# target on 2 cores: 2 ranks >= 1.8x faster), and that cases.csv / summary.csv are identical.
#
#   benchmarks/sharded_evaluation_scaling.sh [RANKS=2] [MAX_CASES=80] [BUILD=build]
#
# Runs configs/eval_paper.yaml with the results/ policies on MAX_CASES evenly spaced drivers
# (x 5 controllers x 2 d0). The calibration is done once beforehand and copied into each
# output directory, so both timings are of the cases alone (the `evaluate:` line) and of the
# whole process (`real`). The `evaluate:` line gives each rank's jobs, wall, busy (inside
# jobs) and CPU time: jobs are handed out on demand, so a rank whose core is shared with
# other work runs fewer of them and both ranks stay busy to the end. On a loaded machine the
# sum of the CPU times against the one-rank CPU time shows the cost of running two ranks.
# `--bind-to none`: OpenMPI would pin 2 ranks to cores 0 and 1.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ranks=${1:-2} cases=${2:-80} build=${3:-$root/build}
E=$build/bin/ecodrive
export OPENBLAS_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(evaluate "$root/configs/eval_paper.yaml" --quiet --threads 1 --set "eval.max_cases=$cases"
  --policy "rmpc_rl=$root/results/policies/paper_rmpc_rl_s1.best.pt"
  --policy "rl=$root/results/policies/paper_rl_s1.best.pt")
"$E" "${args[@]}" --set eval.max_cases=1 --out "$work/calibrate" > /dev/null 2>&1

run() {  # NAME LAUNCHER...
  local name=$1; shift
  mkdir -p "$work/$name"
  cp "$work/calibrate/calibration.csv" "$work/$name/"
  local t0 t1
  t0=$(date +%s.%N)
  "$@" "$E" "${args[@]}" --out "$work/$name" 2> "$work/$name.log" | grep '^evaluate:'
  t1=$(date +%s.%N)
  echo "  $name: process wall time $(awk "BEGIN { printf \"%.1f\", $t1 - $t0 }") s"
}
run one_rank
run "ranks_$ranks" mpirun --oversubscribe --bind-to none -n "$ranks"
for f in cases.csv summary.csv; do
  cmp -s "$work/one_rank/$f" "$work/ranks_$ranks/$f" && echo "  $f: identical" || echo "  $f: DIFFERS"
done
