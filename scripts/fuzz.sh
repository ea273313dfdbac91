#!/usr/bin/env bash
# Fuzzes every reader (fuzz/targets.cc) with libFuzzer for SECONDS each
# (default 20), seeded from fuzz/seeds/ and examples/, as many targets at once
# as there are cores (FUZZ_JOBS). Builds build-fuzz with clang-16
# (scripts/setup.sh installs it). The corpora and any crash inputs are kept in
# a temporary folder; a crash is copied to build-fuzz/crashes/<target>/ (commit
# it to fuzz/regressions/<target>/ with its fix) and fails the run.
# Usage: bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
# Leaks inside third-party libraries we cannot fix (fuzz/lsan.supp says which).
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
SECONDS_PER_TARGET=${1:-20}
JOBS=${FUZZ_JOBS:-$(nproc)}
TARGETS=(ply pcd depth_png observation pose config world obj depth_list groundtruth camera)
# bag: where rosbag's lz4 and libbz2 are installed (fuzz/CMakeLists.txt builds it then).

cmake -S . -B build-fuzz -DCOEXPLORE_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_BUILD_TYPE=None -DCMAKE_UNITY_BUILD=ON \
  "-DCMAKE_CXX_FLAGS=-O1 -g1" -DCOEXPLORE_BUILD_TESTS=OFF -DCOEXPLORE_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)"
[ -x build-fuzz/fuzz/fuzz_bag ] && TARGETS+=(bag)

# Symbolised sanitizer reports, where a symbolizer is installed.
sym=$(command -v llvm-symbolizer-16 || command -v llvm-symbolizer || true)
[ -n "$sym" ] && export ASAN_SYMBOLIZER_PATH=$sym
work=$(mktemp -d "${TMPDIR:-/tmp}/coexplore_fuzz_run.XXXXXX")
trap 'rm -rf "$work"' EXIT
examples=examples/simple_scene
recorded=examples/recorded_trial/recording
declare -A from_examples=(
  [ply]="$examples/human_cloud.ply" [observation]="$examples/human.yaml $examples/robot.yaml"
  [pose]="" [config]="$examples/config.yaml" [depth_png]="" [pcd]="" [world]="" [obj]=""
  [depth_list]="$recorded/robot/depth.txt" [groundtruth]="$recorded/robot/groundtruth.txt"
  [camera]="$recorded/robot/camera.yaml" [bag]="")

# One target: its corpus, then libFuzzer for SECONDS_PER_TARGET; the exit code in $work/<t>.rc.
fuzz_target() {
  local t=$1 corpus=$work/corpus/$1
  mkdir -p "$corpus" "$work/artifacts/$t"
  cp fuzz/seeds/"$t"/* "$corpus"/
  for f in ${from_examples[$t]}; do cp "$f" "$corpus/example_$(basename "$f")"; done
  if [ -d fuzz/regressions/"$t" ]; then cp fuzz/regressions/"$t"/* "$corpus"/; fi
  # One process per target: the readers are single-threaded; -max_len keeps runs fast on large seeds.
  local rc=0 max_len=16384
  [ "$t" = bag ] && max_len=65536  # a bag's connection records alone hold kilobytes of message definitions
  (cd "$work" && "$OLDPWD/build-fuzz/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -max_len="$max_len" \
     -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" \
     "$corpus" >"$work/$t.log" 2>&1) || rc=$?
  echo "$rc" >"$work/$t.rc"
}

echo "fuzz: ${#TARGETS[@]} targets, ${SECONDS_PER_TARGET} s each, $JOBS at a time"
for t in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  fuzz_target "$t" &
done
wait

failed=0
for t in "${TARGETS[@]}"; do
  if [ "$(cat "$work/$t.rc" 2>/dev/null || echo 1)" != 0 ]; then
    failed=1
    mkdir -p build-fuzz/crashes/"$t"
    cp "$work/artifacts/$t"/* build-fuzz/crashes/"$t"/ 2>/dev/null || true
    echo "fuzz: $t FAILED; inputs in build-fuzz/crashes/$t/; log:"
    grep -B2 -A25 -m1 -E "ERROR:|not one line|broken promise|deadly signal|timeout" "$work/$t.log" ||
      tail -30 "$work/$t.log"
  else
    echo "fuzz: $t: $(grep -E "^Done [0-9]+ runs" "$work/$t.log" | tail -1 || true)"
  fi
done
[ "$failed" -eq 0 ] && echo "fuzz: ${#TARGETS[@]} targets, no findings"
exit "$failed"
