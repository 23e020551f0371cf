#!/usr/bin/env bash
# Installs a build into a temporary prefix and uses it as another project would: the files
# are there, an external CMake project (consumer/) finds the package, links ecodrive::safety
# and certifies states with the same decisions as the installed `ecodrive certify`, and so
# does the installed Python package, imported from the prefix.
#   tests/install/install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR
set -euo pipefail
build="$1" consumer="$2"
prefix="$(mktemp -d /tmp/ecodrive_install.XXXXXX)"
trap 'rm -rf "$prefix"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }
run_logged() {  # run_logged LOG COMMAND...: the command's output only when it fails
  local log="$1"; shift
  "$@" > "$log" 2>&1 || { cat "$log" >&2; fail "failed: $*"; }
}

run_logged "$prefix/install.log" cmake --install "$build" --prefix "$prefix"
for f in bin/ecodrive include/ecodrive/lib/safety/tube_mpc.h include/ecodrive/lib/config/mpc_config.h \
         lib/cmake/ecodrive/ecodriveConfig.cmake lib/cmake/ecodrive/ecodrive-safety-targets.cmake; do
  [[ -e "$prefix/$f" ]] || fail "cmake --install did not install $f"
done

run_logged "$prefix/configure.log" cmake -S "$consumer" -B "$prefix/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release
run_logged "$prefix/build.log" cmake --build "$prefix/consumer" -j2

site="$(ls -d "$prefix"/lib/python3*/site-packages)"
printf 'x1,x2,u_rl,v_c\n' > "$prefix/states.csv"
states=("40 0 1.0 15" "25 -1 3 10" "60 2 -2 20" "5 0 1.0 20")
for s in "${states[@]}"; do read -r x1 x2 u v <<< "$s"; printf '%s,%s,%s,%s\n' "$x1" "$x2" "$u" "$v" >> "$prefix/states.csv"; done
"$prefix/bin/ecodrive" certify --in "$prefix/states.csv" --out "$prefix/certified.csv" 2> /dev/null
certified=0
for i in "${!states[@]}"; do
  read -r x1 x2 u v <<< "${states[$i]}"
  got="$("$prefix/consumer/certify_one_state" "$x1" "$x2" "$u" "$v")"
  want="$(awk -F, -v row=$((i + 2)) 'NR == row {print $6, $5}' "$prefix/certified.csv")"
  [[ "$got" == "$want" ]] || fail "state ${states[$i]}: the external project gives '$got', ecodrive certify '$want'"
  [[ "$got" == certified* ]] && certified=$((certified + 1))
  py="$(cd / && PYTHONPATH="$site" /usr/bin/python3 -c "
import sys, numpy as np, ecodrive
assert ecodrive.__file__.startswith('$prefix'), ecodrive.__file__
u, status, _ = ecodrive.Certifier().certify(np.array([[$x1, $x2]]), np.array([$u]), v_c=np.array([$v]))
print(f'{status[0]} {u[0]:.12g}')
" 2>&1)" || fail "the installed Python package: $py"
  [[ "$py" == "$want" ]] || fail "state ${states[$i]}: the installed Python package gives '$py', ecodrive certify '$want'"
done
[[ $certified -ge 3 ]] || fail "only $certified of ${#states[@]} states certified: the comparison proves little"
echo "install_test: ${#states[@]} states ($certified certified): the external project, the installed ecodrive certify and the installed Python package decide alike"
