#!/usr/bin/env bash
# The README's run command: set up, build, then the main job: helixd on the simulated arm at
# 1 kHz, publishing over DDS on 127.0.0.1 (config/helixd.yaml unless --config is given).
# Every argument goes on to helixd (tools/run.sh --config my.yaml --log /tmp/run.csv).
# Stop it with Ctrl-C (or kill %1 when started with &); drive it from a second terminal with
# build/bin/helixctl (see the README).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null
for argument in "$@"; do
  case "$argument" in
    --config | --config=*) exec build/bin/helixd "$@" ;;
  esac
done
exec build/bin/helixd --config config/helixd.yaml "$@"
