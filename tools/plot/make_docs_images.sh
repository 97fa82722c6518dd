#!/usr/bin/env bash
# Regenerates the README pictures in docs/ from the seed's cases (needs build/bin/helix with
# the reach command, and Debian's python3-matplotlib). Usage: tools/plot/make_docs_images.sh [BIN_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/bin}
out=docs
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
case2="--deg 0 -40 0 -110 0 90 0"

# Seed 1.2 b/c: frames and screw axes at case 2, space and body form.
$bin/helix plot robot $case2 --out "$work/robot_case2_space"
$bin/helix plot robot --form body $case2 --out "$work/robot_case2_body"
# Seed 1.2 g, Figures 1.4-1.7: ellipsoids at q = 0 (singular) and at case 2.
$bin/helix plot ellipsoid 0 0 0 0 0 0 0 --out "$work/ellipsoid_home"
$bin/helix plot ellipsoid $case2 --out "$work/ellipsoid_case2"
# Seed 3.3/3.5, Figures 3.11-3.16 and 3.27-3.32: forward reach without and with the wall.
$bin/helix reach --goal 0.75 0 0.3 --trace "$work/forward_ik.csv" >/dev/null || true
$bin/helix plot reach --trace "$work/forward_ik.csv" --case forward --out "$work/reach_forward"
$bin/helix reach --goal 0.75 0 0.3 --wall 0 0 1 0 0 0.29 --trace "$work/forward_wall.csv" >/dev/null || true
$bin/helix plot reach --trace "$work/forward_wall.csv" --case forward --seed-wall --out "$work/reach_forward_wall"
# Seed 3.6, Figures 3.43-3.45: the four controllers in each case.
for c in forward side backward; do
  $bin/helix plot compare --case $c --out "$work/compare_$c"
done
# A jerk-limited move on Franka's FCI limits: velocity, acceleration and jerk against them.
$bin/helix traj --model config/panda-fci.yaml --from 0 0 0 -1.5 0 1.5 0 --to 0.5 0.2 -0.3 -1 0.1 2 0.4 \
  --csv "$work/move.csv" --check
$bin/helix plot traj --model config/panda-fci.yaml --csv "$work/move.csv" --out "$work/traj_panda_fci"
cp "$work"/*.png "$out"/
ls -la "$out"/*.png
