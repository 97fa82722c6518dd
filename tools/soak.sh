#!/usr/bin/env bash
# Runs the whole suite RUNS times in a row (default 20) with a CPU hog on every core, to show
# it does not flake on a loaded machine: tools/soak.sh [RUNS]. Builds first (tools/setup.sh);
# the hog is one busy shell loop per core, stopped when this script ends. Prints one line per
# run and exits non-zero at the first failing run (its ctest output is kept in build/soak-N.log).
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-20}"
tools/setup.sh >/dev/null
hogs=()
cleanup() { for pid in "${hogs[@]}"; do kill "$pid" 2>/dev/null || true; done; }
trap cleanup EXIT
for _ in $(seq "$(nproc)"); do
  ( while :; do :; done ) &
  hogs+=("$!")
done
for run in $(seq "$runs"); do
  start=$(date +%s)
  if ctest --test-dir build -j2 --timeout 900 >"build/soak-$run.log" 2>&1; then
    echo "soak run $run/$runs: passed ($(( $(date +%s) - start )) s, load $(cut -d' ' -f1 /proc/loadavg))"
  else
    echo "soak run $run/$runs: FAILED, see build/soak-$run.log:"
    grep -E "^\s*[0-9]+ - |tests failed" "build/soak-$run.log" || true
    exit 1
  fi
done
