#!/usr/bin/env bash
# The README's test command: set up, build, run the whole suite.
#   tools/test.sh              build/, the whole suite (what CI runs)
#   tools/test.sh --sanitize   build-asan/, AddressSanitizer + UndefinedBehaviorSanitizer, the whole suite
#   tools/test.sh --tsan       build-tsan/, ThreadSanitizer, the DDS bridge, loop and logging tests
# Sanitizer builds leave the benchmarks out (they time code, which instrumented code cannot
# show) and build with debug information so every report has file:line stacks. The ASan tree
# builds at -O1 -g1 (ASan's recommended level; line tables are all a stack needs): its
# controller files take several CPU-minutes and 6.5 GB each at -O2 -g on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
sanitizers="$(pwd)/tools/sanitizers"
case "$mode" in
  "")
    tools/setup.sh
    ctest --test-dir build --output-on-failure -j2 --timeout 900
    ;;
  --sanitize)
    HELIX_BUILD_DIR=build-asan tools/setup.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DHELIX_SANITIZE=ON -DHELIX_BUILD_BENCHMARKS=OFF
    # halt_on_error: the first finding fails its test; detect_leaks: every test binary exits
    # through its destructors, so a leak is ours (Fast DDS internals are suppressed by name).
    export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    export LSAN_OPTIONS="suppressions=$sanitizers/lsan.supp"
    ctest --test-dir build-asan --output-on-failure -j2 --timeout 1800
    ;;
  --tsan)
    HELIX_BUILD_DIR=build-tsan HELIX_BUILD_TARGETS="dds_bridge_test dds_daemon_test runtime_core_test controller_test log_file_test helixd helixctl helix-sim-driver" \
      tools/setup.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHELIX_SANITIZE_THREAD=ON \
      -DHELIX_BUILD_BENCHMARKS=OFF
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$sanitizers/tsan.supp"
    # Every test of the binaries built above: the DDS bridge and daemon-over-DDS tests, the loop
    # (runtime_core_test), the controller with its off-loop planning worker and the script tests
    # with the logging thread (controller_test), the log files (log_file_test). The tree holds
    # the suite's other tests unbuilt (*_NOT_BUILT) and the package and README tests.
    ctest --test-dir build-tsan --output-on-failure -j2 --timeout 1800 \
      -E '(_NOT_BUILT$|^install_|^readme_commands$|^FuzzCorpus\.)'
    ;;
  *)
    echo "usage: tools/test.sh [--sanitize|--tsan]" >&2
    exit 2
    ;;
esac
