#!/usr/bin/env bash
# The README's run command: set up, build, then the main job: helixd on the simulated arm at
# 1 kHz, publishing over DDS on 127.0.0.1 (config/helixd.yaml). Stop it with Ctrl-C.
# Drive it from a second terminal with build/bin/helixctl (see the README).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null
exec build/bin/helixd --config config/helixd.yaml "$@"
