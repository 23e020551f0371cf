#!/bin/bash
# Reproduces results/ (issue 5): trains the paper-scale runs that do not exist yet, evaluates
# them, builds the figures and report.md, and copies the small artefacts into results/.
#
#   scripts/reproduce_paper.sh [--data-dir DIR] [--runs DIR] [--results DIR] [--seeds "1 2 3"]
#
# Training: ~10 min per run alone on this 2-core machine, two runs side by side (~12 min per
# pair); rerunning skips every finished run (a run directory with policy.pt) and resumes an
# interrupted one. Evaluations: ~30 s each. Needs build/bin/ecodrive (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=../shared/data RUNS=runs RESULTS=results SEEDS="1 2 3"
while [ $# -gt 0 ]; do
  case "$1" in
    --data-dir) DATA=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --results) RESULTS=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) echo "reproduce_paper.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
E=build/bin/ecodrive
[ -x "$E" ] || { echo "reproduce_paper.sh: $E not built; run scripts/setup.sh first" >&2; exit 2; }
export OPENBLAS_NUM_THREADS=1

train() {  # CONFIG SEED NAME
  local run=$RUNS/$3
  if [ -f "$run/policy.pt" ]; then echo "train: $run done"; return; fi
  if [ -d "$run" ]; then "$E" train --resume "$run" --data-dir "$DATA"
  else "$E" train "$1" --set seed="$2" --out "$run" --data-dir "$DATA"; fi
}

# 1. Training (paper §V-B: rmpc_rl and rl, three seeds; §V-C: scenario B), two at a time.
jobs_list=()
for s in $SEEDS; do jobs_list+=("configs/paper_rmpc_rl.yaml $s paper_rmpc_rl_s$s" "configs/paper_rl.yaml $s paper_rl_s$s"); done
jobs_list+=("configs/paper_rmpc_rl_b.yaml 1 paper_rmpc_rl_b_s1")
mkdir -p "$RUNS"
for ((i = 0; i < ${#jobs_list[@]}; i += 2)); do
  pids=()
  for j in $i $((i + 1)); do
    [ $j -lt ${#jobs_list[@]} ] || continue
    read -r cfg seed name <<< "${jobs_list[$j]}"
    train "$cfg" "$seed" "$name" > "$RUNS/$name.log" 2>&1 & pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || { echo "reproduce_paper.sh: a training run failed (see $RUNS/*.log)" >&2; exit 1; }; done
done

# 2. Evaluation. `rmpc_rl` / `rl` are each run's best validated policy (best_policy.pt,
#    train.validation); `*_final` are the actors at the end of training.
PAPER_CONTROLLERS='eval.controllers=[idm, "idm_c:idm:C", rmpc, rmpc_rl, rl, "rmpc_rl_final:rmpc_rl", "rl_final:rl"]'
seed_dirs=()
for s in $SEEDS; do
  "$E" evaluate configs/eval_paper.yaml --data-dir "$DATA" --out "$RESULTS/eval_paper_s$s" --set "$PAPER_CONTROLLERS" \
    --policy rmpc_rl="$RUNS/paper_rmpc_rl_s$s/best_policy.pt" --policy rl="$RUNS/paper_rl_s$s/best_policy.pt" \
    --policy rmpc_rl_final="$RUNS/paper_rmpc_rl_s$s/policy.pt" --policy rl_final="$RUNS/paper_rl_s$s/policy.pt"
  seed_dirs+=("$RESULTS/eval_paper_s$s")
done
first=$(echo $SEEDS | cut -d' ' -f1)
"$E" evaluate configs/eval_per_event.yaml --data-dir "$DATA" --out "$RESULTS/eval_per_event" \
  --policy rmpc_rl="$RUNS/paper_rmpc_rl_s$first/best_policy.pt" --policy rl="$RUNS/paper_rl_s$first/best_policy.pt"
"$E" evaluate configs/eval_scenarios.yaml --data-dir "$DATA" --out "$RESULTS/eval_scenarios" \
  --policy rmpc_rl_B="$RUNS/paper_rmpc_rl_b_s1/best_policy.pt" --policy rmpc_rl_C="$RUNS/paper_rmpc_rl_s$first/best_policy.pt"
"$E" evaluate configs/eval_drive_cycles.yaml --data-dir "$DATA" --out "$RESULTS/eval_drive_cycles" \
  --set 'eval.controllers=[idm, rmpc, rmpc_rl]' --policy rmpc_rl="$RUNS/paper_rmpc_rl_s$first/best_policy.pt"

# 3. Figures and report.md.
run_dirs=()
for s in $SEEDS; do run_dirs+=("$RUNS/paper_rmpc_rl_s$s"); done
for s in $SEEDS; do run_dirs+=("$RUNS/paper_rl_s$s"); done
run_dirs+=("$RUNS/paper_rmpc_rl_b_s1")
/usr/bin/python3 scripts/make_report.py --eval "$RESULTS/eval_paper_s$first" "$RESULTS/eval_per_event" \
  "$RESULTS/eval_drive_cycles" --scenarios "$RESULTS/eval_scenarios" --runs "${run_dirs[@]}" \
  --seeds "${seed_dirs[@]}" --out "$RESULTS"

# 4. The small artefacts: policies (best and final), training metrics and validation logs.
mkdir -p "$RESULTS/policies" "$RESULTS/metrics"
for r in "${run_dirs[@]}"; do
  n=$(basename "$r")
  cp "$r/best_policy.pt" "$RESULTS/policies/$n.best.pt"
  cp "$r/policy.pt" "$RESULTS/policies/$n.final.pt"
  cp "$r/metrics.csv" "$RESULTS/metrics/$n.csv"
  cp "$r/validation.csv" "$RESULTS/metrics/$n.validation.csv"
done
echo "reproduce_paper.sh: done; see $RESULTS/report.md"
