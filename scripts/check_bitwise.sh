#!/usr/bin/env bash
# The bitwise check of issue 22: runs the paper formulation through the five closed loops
# (training + validation, evaluation, SUMO co-simulation, the Python VecEnv) on a build of
# the current tree and compares every output with the references generated at 48c5bb6
# (tests/data/bitwise_48c5bb6/, README.md there). Timing columns are left out; columns a
# later commit adds are ignored; every reference column must be there with the same text.
#
#   scripts/check_bitwise.sh [--build DIR] [--source DIR] [--out DIR] [--only LEGS] [--generate]
#     --build DIR   CMake build with bin/ecodrive and python/ecodrive (default: SOURCE/build)
#     --source DIR  the tree whose configs and policy are used (default: this script's tree)
#     --out DIR     where the runs go (default: a temporary directory, removed on success)
#     --only LEGS   comma-separated subset of train,eval,sumo,python (default: all)
#     --generate    only run, do not compare (how the references were made; see their README)
#     --references DIR  compare with DIR instead of tests/data/bitwise_48c5bb6
# Exit 0: every compared file matches. Needs ~2 min on one core.
#
# The paper formulation is pinned from ONE list, scripts/bitwise/paper_pins.txt: a commit
# that adds a config key which changes the certified behaviour adds `key=off-value` there.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_dir="$(cd "$here/.." && pwd)"
references="$(cd "$here/.." && pwd)/tests/data/bitwise_48c5bb6"
build="" out="" only="train,eval,sumo,python" generate=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --source) source_dir="$(cd "$2" && pwd)"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --generate) generate=1; shift ;;
    --references) references="$(cd "$2" && pwd)"; shift 2 ;;
    *) echo "check_bitwise: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
build="$(cd "${build:-$source_dir/build}" && pwd)"
bin="$build/bin/ecodrive"
[[ -x "$bin" ]] || { echo "check_bitwise: no executable $bin (build the ecodrive target)" >&2; exit 2; }
keep_out=1
if [[ -z "$out" ]]; then out="$(mktemp -d /tmp/check_bitwise.XXXXXX)"; keep_out=0; fi
mkdir -p "$out"

# The pins as `--set` arguments (comments and blank lines skipped).
pins=()
while IFS= read -r line; do
  line="${line%%#*}"; line="${line//[[:space:]]/}"
  [[ -n "$line" ]] && pins+=(--set "$line")
done < "$here/bitwise/paper_pins.txt"

policy="$source_dir/results/policies/paper_rmpc_rl_s1.best.pt"
export OPENBLAS_NUM_THREADS=1
wants() { [[ ",$only," == *",$1,"* ]]; }
run() { echo "+ $*" >&2; nice "$@" > "$out/$leg.log" 2>&1 || { cat "$out/$leg.log" >&2; exit 1; }; }

cd "$source_dir"
if wants train; then
  leg=train; rm -rf "$out/train"
  run "$bin" train configs/paper_rmpc_rl.yaml "${pins[@]}" --set train.episodes=60 \
    --set train.validation.every_episodes=20 --out "$out/train"
fi
if wants eval; then
  leg=eval; rm -rf "$out/eval"
  run "$bin" evaluate configs/eval_paper.yaml "${pins[@]}" --set eval.max_cases=60 \
    --set 'eval.controllers=[idm, "idm_c:idm:C", rmpc, rmpc_rl]' --policy "rmpc_rl=$policy" \
    --out "$out/eval" --threads 2 --quiet
fi
if wants sumo; then
  leg=sumo; rm -rf "$out/sumo"
  run "$bin" cosim configs/sumo_quick.yaml "${pins[@]}" --set 'cosim.controllers=[idm, rmpc, rmpc_rl]' \
    --policy "rmpc_rl=$policy" --out "$out/sumo"
fi
if wants python; then
  leg=python; mkdir -p "$out/python"
  PYTHONPATH="$build/python" PYTHONDONTWRITEBYTECODE=1 run /usr/bin/python3 "$here/bitwise/vecenv_rollout.py" \
    configs/paper_rmpc_rl.yaml "$policy" "$out/python/rollout.csv" "${pins[@]}"
fi
[[ $generate -eq 1 ]] && { echo "check_bitwise: outputs in $out"; exit 0; }

# Every file of the references under the legs that ran is compared.
files=()
for l in train eval sumo python; do
  wants "$l" && while IFS= read -r f; do files+=("${f#"$references"/}"); done < <(find "$references/$l" -type f | sort)
done
status=0
/usr/bin/python3 - "$references" "$out" "${files[@]}" <<'PY' || status=$?
import csv, os, sys
ref_dir, out_dir, files = sys.argv[1], sys.argv[2], sys.argv[3:]
# Wall-clock measurements: they differ between any two runs.
TIMING = {"cert_ms_mean", "cert_ms_max", "wall_time_s", "validation_time_s", "solve_time_ms"}


def same_policy(ref, cur):
    """An exported policy: the same bytes, or else the same weights (bit for bit), TorchScript
    code, attributes and metadata.json except config_hash, which hashes the resolved config's
    YAML and so changes with every config key a later commit adds."""
    if open(ref, "rb").read() == open(cur, "rb").read():
        return True, "bytes"
    import json, zipfile
    import torch
    a, b = torch.jit.load(ref, map_location="cpu"), torch.jit.load(cur, map_location="cpu")
    sa, sb = a.state_dict(), b.state_dict()
    if list(sa) != list(sb):
        return False, "parameter names differ"
    for k in sa:
        if sa[k].dtype != sb[k].dtype or sa[k].shape != sb[k].shape or \
                sa[k].contiguous().numpy().tobytes() != sb[k].contiguous().numpy().tobytes():
            return False, f"parameter {k} differs"
    if a.code != b.code:
        return False, "TorchScript code differs"
    for attr in ("obs_dim", "action_max", "state_names", "state_units", "algorithm", "weights_checksum"):
        if getattr(a, attr) != getattr(b, attr):
            return False, f"attribute {attr} differs"
    def metadata(path):
        with zipfile.ZipFile(path) as z:
            m = json.loads(z.read(next(n for n in z.namelist() if n.endswith("extra/metadata.json"))))
        m.pop("config_hash")
        return m
    if metadata(ref) != metadata(cur):
        return False, "metadata.json differs"
    return True, "bytes differ only in config_hash: weights, code, attributes and metadata the same"


failed = 0
for name in files:
    ref, cur = f"{ref_dir}/{name}", f"{out_dir}/{name}"
    if not os.path.exists(cur):
        print(f"DIFFERENT: {name}: not written"); failed += 1; continue
    if name.endswith(".pt"):
        same, how = same_policy(ref, cur)
        print(f"{'same' if same else 'DIFFERENT'}: {name} ({how})")
        failed += not same
        continue
    if not name.endswith(".csv"):
        same = open(ref, "rb").read() == open(cur, "rb").read()
        print(f"{'same' if same else 'DIFFERENT'}: {name} (bytes)")
        failed += not same
        continue
    r, c = list(csv.reader(open(ref))), list(csv.reader(open(cur)))
    cols = [i for i, h in enumerate(r[0]) if h not in TIMING]
    missing = [r[0][i] for i in cols if r[0][i] not in c[0]]
    if missing:
        print(f"DIFFERENT: {name}: columns missing: {missing}"); failed += 1; continue
    where = {h: i for i, h in enumerate(c[0])}
    if len(r) != len(c):
        print(f"DIFFERENT: {name}: {len(r) - 1} reference rows, {len(c) - 1} now"); failed += 1; continue
    bad = [(k, r[0][i], r[k][i], c[k][where[r[0][i]]]) for k in range(1, len(r)) for i in cols
           if r[k][i] != c[k][where[r[0][i]]]]
    if bad:
        k, h, a, b = bad[0]
        print(f"DIFFERENT: {name}: {len(bad)} values, first row {k} column {h}: reference {a}, now {b}")
        failed += 1
    else:
        extra = len(c[0]) - len(set(c[0]) & set(r[0]))
        print(f"same: {name} ({len(r) - 1} rows x {len(cols)} columns" + (f"; {extra} new columns ignored)" if extra else ")"))
sys.exit(1 if failed else 0)
PY
[[ $status -eq 0 && $keep_out -eq 0 ]] && rm -rf "$out"
exit $status
