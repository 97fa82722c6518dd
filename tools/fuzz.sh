#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and UBSan into
# build-fuzz/ and runs each one in turn for SECONDS (default 600), at low priority, one at a
# time. Each run starts from the kept corpus tests/fuzz/corpus/TARGET/ and merges back only the
# inputs that reach new code. A crash, leak, sanitizer report, timeout (10 s an input) or an
# input needing more than 2 GB is a finding: written to build-fuzz/findings/TARGET/, and the
# script exits 1 after the last target.
#   tools/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_robot_model fuzz_daemon_config fuzz_script fuzz_pa1_files fuzz_pose_point_files
           fuzz_batch_lines fuzz_request_validation fuzz_trajectory_csv)
fi

export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd .. && pwd)}"
CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DHELIX_FUZZ=ON -DHELIX_BUILD_TESTS=OFF \
  -DHELIX_BUILD_BENCHMARKS=OFF -DHELIX_BUILD_DAEMON=OFF >/dev/null
nice -n 10 cmake --build build-fuzz --parallel "${HELIX_JOBS:-$(nproc)}" --target "${targets[@]}"

failed=()
for t in "${targets[@]}"; do
  corpus="tests/fuzz/corpus/$t"
  work="build-fuzz/corpus/$t"
  findings="build-fuzz/findings/$t"
  mkdir -p "$corpus" "$work" "$findings"
  dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  echo "== $t: $seconds s"
  if ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" nice -n 15 "build-fuzz/bin/$t" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$findings/" "${dict[@]}" "$work" "$corpus" 2>"build-fuzz/$t.log"; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$t.log" | grep -o '[0-9]*$')
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "build-fuzz/$t.log" | tail -n 1)
    echo "   no finding ($runs runs, $cov)"
  else
    echo "   FINDING: see build-fuzz/$t.log and $findings/"
    failed+=("$t")
  fi
  # Keep only the inputs that add coverage to the kept corpus.
  nice -n 15 "build-fuzz/bin/$t" -merge=1 "${dict[@]}" "$corpus" "$work" >/dev/null 2>&1 || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "findings in: ${failed[*]}"
  exit 1
fi
