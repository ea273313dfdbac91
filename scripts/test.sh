#!/usr/bin/env bash
# Builds coexplore (installing what it needs) and runs every test under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
# The ROS 1 layer is built and tested too (COEXPLORE_ROS=OFF bash scripts/test.sh skips it).
COEXPLORE_ROS=${COEXPLORE_ROS:-ON} bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
