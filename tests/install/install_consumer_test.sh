#!/usr/bin/env bash
# Installs the build tree BUILD into SCRATCH/prefix, checks that the installed tools default to
# the installed data, builds the consumer project (find_package(helix CONFIG)) against that
# prefix, and compares its FK of the Panda with the installed `helix kin fk` on the same q.
# Usage: install_consumer_test.sh CMAKE BUILD CONSUMER_SOURCE SCRATCH CXX [LAUNCHER]
set -euo pipefail
cmake_exe=$1 build=$2 consumer=$3 scratch=$4 cxx=$5 launcher=${6:-}
prefix=$scratch/prefix

fail() { echo "install test: $*" >&2; exit 1; }
run_logged() {  # run_logged LOG COMMAND...: quiet unless it fails
  local log=$1; shift
  "$@" > "$log" 2>&1 || { cat "$log" >&2; fail "failed: $*"; }
}

rm -rf "$scratch"
mkdir -p "$scratch"
run_logged "$scratch/install.log" "$cmake_exe" --install "$build" --prefix "$prefix"

for tool in helix helixd; do
  [ -x "$prefix/bin/$tool" ] || fail "$prefix/bin/$tool not installed"
done
for file in share/helix/config/panda.yaml share/helix/config/dds/loopback.xml share/helix/idl/JointState.idl \
            share/helix/plot/helix_plot.py; do
  [ -e "$prefix/$file" ] || fail "$prefix/$file not installed"
done

# The installed tools name the installed data in their --help, not the source tree's.
expect_in_help() {  # expect_in_help PATH COMMAND...
  local path=$1; shift
  local help
  help=$("$@" --help) || fail "$* --help failed"
  grep -qF "$path" <<< "$help" || fail "$* --help does not name $path:
$help"
}
expect_in_help "$prefix/share/helix/config" "$prefix/bin/helix"
expect_in_help "$prefix/share/helix/config/panda.yaml" "$prefix/bin/helix" kin fk
expect_in_help "$prefix/share/helix/plot/helix_plot.py" "$prefix/bin/helix" plot robot
expect_in_help "$prefix/share/helix/config/helixd.yaml" "$prefix/bin/helixd"
if [ -x "$prefix/bin/helixctl" ]; then
  expect_in_help "$prefix/share/helix/config/dds/loopback.xml" "$prefix/bin/helixctl"
fi

# Public headers only: the controller's member definitions are compiled into the library.
for header in include/helix/model/robot_model_loader.hpp include/helix/runtime/types/request_kinds.hpp \
              include/helix/runtime/controller/controller.hpp; do
  [ -e "$prefix/$header" ] || fail "$prefix/$header not installed"
done
[ ! -e "$prefix/include/helix/runtime/controller/controller_impl.hpp" ] || fail "controller_impl.hpp installed"

configure=("$cmake_exe" -S "$consumer" -B "$scratch/consumer-build" -DCMAKE_BUILD_TYPE=Release
           -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx")
[ -n "$launcher" ] && configure+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
run_logged "$scratch/consumer-configure.log" "${configure[@]}"
run_logged "$scratch/consumer-build.log" "$cmake_exe" --build "$scratch/consumer-build"

q=(0.3 -0.5 0.2 -2.0 0.1 1.8 0.4)
consumer_T=$("$scratch/consumer-build/panda_fk" "${q[@]}") || fail "panda_fk failed"
helix_T=$("$prefix/bin/helix" kin fk --batch <<< "${q[*]}") || fail "installed helix kin fk failed"
echo "consumer:       $consumer_T"
echo "helix kin fk:   $helix_T"
awk -v a="$consumer_T" -v b="$helix_T" 'BEGIN {
  n = split(a, x, " "); m = split(b, y, " ");
  if (n != 16 || m != 16) { print "expected 16 numbers each, got " n " and " m; exit 1 }
  for (i = 1; i <= 16; ++i) {
    d = x[i] - y[i]; if (d < 0) d = -d;
    if (d > 1e-12) { print "entry " i ": " x[i] " vs " y[i]; exit 1 }
  }
}' || fail "the consumer's T differs from helix kin fk"
echo "install test: ok"
