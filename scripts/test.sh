#!/usr/bin/env bash
# Builds coexplore (installing what it needs) and runs every test under ctest,
# then the sanitizer and fuzz stages (COEXPLORE_SANITIZE_CHECKS, below).
set -euo pipefail
cd "$(dirname "$0")/.."
# The ROS 1 layer and the Python module are built and tested too (COEXPLORE_ROS=OFF
# or COEXPLORE_PYTHON=OFF bash scripts/test.sh skips one); a module that cannot be
# built fails the run instead of dropping its tests.
# The sanitizer and fuzz stages after the suite (below): ON (the default), full or OFF.
mode=${COEXPLORE_SANITIZE_CHECKS:-ON}
mode=${mode^^}
case "$mode" in
  ON|FULL|OFF) ;;
  *) echo "test.sh: COEXPLORE_SANITIZE_CHECKS must be ON, full or OFF, got '$COEXPLORE_SANITIZE_CHECKS'" >&2; exit 1 ;;
esac
export COEXPLORE_SANITIZE_CHECKS=$mode  # setup.sh installs clang-16 unless OFF
COEXPLORE_ROS=${COEXPLORE_ROS:-ON} COEXPLORE_PYTHON=${COEXPLORE_PYTHON:-ON} bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
# Sanitizers and fuzzing. COEXPLORE_SANITIZE_CHECKS=ON (the default): the unit
# tests of the layers that take outside input (base, io, sensor, map, sim,
# engine: readers, cameras, grids, worlds, the engine's checks) and the fuzz
# replay under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan, -O1),
# then every reader under libFuzzer (scripts/fuzz.sh, FUZZ_SECONDS each).
# full: the whole suite under the sanitizers instead of those layers (about
# 21 minutes on 2 cores instead of 10; docs/RELIABILITY.md). OFF: neither stage.
[ "$mode" != OFF ] || exit 0
# Each source of build-asan is compiled alone (no unity build, unlike build/):
# that also checks that every source of those layers compiles with its own includes.
cmake -S . -B build-asan -DCMAKE_UNITY_BUILD=OFF -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -g1" -DCOEXPLORE_SANITIZE=ON \
  -DCOEXPLORE_BUILD_BENCH=OFF -DCOEXPLORE_PYTHON=OFF -DCOEXPLORE_ROS=OFF >/dev/null
if [ "$mode" = FULL ]; then
  # Left out: install and python (no code of ours compiled), and the long
  # whole-trial tests (20-600 s trials and the committed-trial replays, 5-20x
  # slower under ASan; the short trials, study runner and CLI tests stay in).
  cmake --build build-asan -j"$(nproc)"
  select=(-LE 'install|python' -E 'CommittedTrials|TrialTest\.(SkippingTheUnread|SubsampledRobotCamera|SameSeedSameTrial)')
else
  layers=(base io sensor map sim engine)
  targets=(coexplore_fuzz_replay_test)
  for l in "${layers[@]}"; do targets+=("coexplore_${l}_test"); done
  cmake --build build-asan -j"$(nproc)" --target "${targets[@]}"
  # The label filter is also what leaves out the other targets' placeholders
  # (<target>_NOT_BUILT, which always fail: they carry no label).
  select=(-L "^($(IFS='|'; echo "${layers[*]}")|fuzz)\$")
fi
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp" \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900 "${select[@]}"

bash scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
