#!/usr/bin/env bash
# The README's run command: set up, build, then the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null
bin=build/bin
echo "== helix kin fk: Panda, seed case 2 (degrees)"
$bin/helix kin fk --deg 0 -40 0 -110 0 90 0
echo "== helix kin manip at the same pose"
$bin/helix kin manip --deg 0 -40 0 -110 0 90 0
echo "== helix kin singular at q = 0"
$bin/helix kin singular 0 0 0 0 0 0 0
