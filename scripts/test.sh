#!/usr/bin/env bash
# Sets ecodrive up (scripts/setup.sh) and runs the default test suite: every test
# except those labelled slow (run those with: ctest --test-dir build -L slow).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" "$root/build"
export OPENBLAS_NUM_THREADS=1
ctest --test-dir "$root/build" -LE slow --output-on-failure -j2 --timeout 600
