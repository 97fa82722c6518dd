#!/usr/bin/env bash
# Installs what helix needs from Debian (only what is missing), configures and builds into
# build/. Safe to run again: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config ccache
  libeigen3-dev libyaml-cpp-dev libcli11-dev libgtest-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen libboost-dev
  liborocos-kdl-dev python3-matplotlib libexpat1-dev libssl-dev libtinyxml2-dev
  cyclonedds-dev cyclonedds-tools clang libclang-rt-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "helix setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

# ccache keeps compiled objects between clones and runs on this machine (CI builds a fresh
# clone each time); CCACHE_BASEDIR makes its keys independent of where the clone lives.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd .. && pwd)}"
# HELIX_BUILD_DIR (default build) and HELIX_BUILD_TARGETS (default all) let tools/test.sh
# build its sanitizer trees with the same steps; extra arguments go to cmake. HELIX_JOBS
# (default: the core count; ninja alone would run two more) bounds the compilers at once.
build_dir="${HELIX_BUILD_DIR:-build}"
jobs="${HELIX_JOBS:-$(nproc)}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache "$@"
if [ -n "${HELIX_BUILD_TARGETS:-}" ]; then
  # shellcheck disable=SC2086 # a space-separated list of targets
  cmake --build "$build_dir" --parallel "$jobs" --target $HELIX_BUILD_TARGETS
else
  cmake --build "$build_dir" --parallel "$jobs"
fi
