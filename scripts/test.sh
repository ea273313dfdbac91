#!/usr/bin/env bash
# Builds coexplore (installing what it needs) and runs every test under ctest.
# With COEXPLORE_SANITIZE_CHECKS=ON it then runs the suite again under
# AddressSanitizer + UndefinedBehaviorSanitizer (build-asan) and every reader
# under libFuzzer (scripts/fuzz.sh), FUZZ_SECONDS each. Those two stages are off
# by default until they have passed on the merged tree within CI's time budget
# (issue 17).
set -euo pipefail
cd "$(dirname "$0")/.."
# The ROS 1 layer and the Python module are built and tested too (COEXPLORE_ROS=OFF
# or COEXPLORE_PYTHON=OFF bash scripts/test.sh skips one); a module that cannot be
# built fails the run instead of dropping its tests.
COEXPLORE_ROS=${COEXPLORE_ROS:-ON} COEXPLORE_PYTHON=${COEXPLORE_PYTHON:-ON} bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
[ "${COEXPLORE_SANITIZE_CHECKS:-OFF}" = ON ] || exit 0

# Sanitizers: -O1, tests only. Left out: the labels install and python (no code
# of ours compiled), and the long whole-trial tests (kAsanSkipped: 20-600 s
# trials and the committed-trial replays, 5-20x slower under ASan; the short
# trials, study runner, custom-world study and CLI tests stay in).
kAsanSkipped='CommittedTrials|TrialTest\.(SkippingTheUnread|SubsampledRobotCamera|SameSeedSameTrial)'
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -g1" -DCOEXPLORE_SANITIZE=ON \
  -DCOEXPLORE_BUILD_BENCH=OFF -DCOEXPLORE_PYTHON=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900 -LE 'install|python' -E "$kAsanSkipped"

bash scripts/fuzz.sh "${FUZZ_SECONDS:-15}"
