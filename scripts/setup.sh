#!/usr/bin/env bash
# Installs the Debian 12 packages coexplore needs (when missing), then
# configures and builds it in ./build. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake pkg-config
  libeigen3-dev libembree-dev libtbb-dev libyaml-cpp-dev libcli11-dev
  libspdlog-dev libfmt-dev nlohmann-json3-dev liboctomap-dev libassimp-dev
  libstb-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib python3-yaml
  pybind11-dev python3-dev python3-pytest python3-numpy
  python3-mypy)  # the Python tests type-check scripts against the stub (test_typing.py)
# The fuzz targets (scripts/fuzz.sh: libFuzzer, ASan, UBSan), only when the
# sanitizer stages run (scripts/test.sh sets COEXPLORE_SANITIZE_CHECKS=ON unless told otherwise).
sanitize=${COEXPLORE_SANITIZE_CHECKS:-OFF}
if [ "${sanitize^^}" != OFF ]; then
  PACKAGES+=(clang-16 libclang-rt-16-dev)
fi
# The ROS 1 layer (src/coexplore/ros), only when COEXPLORE_ROS=ON (scripts/test.sh
# sets it): Debian 12's own ROS 1 packages, about 120 with their dependencies.
COEXPLORE_ROS=${COEXPLORE_ROS:-OFF}
if [ "$COEXPLORE_ROS" = ON ]; then
  PACKAGES+=(libroscpp-dev libsensor-msgs-dev libnav-msgs-dev libtrajectory-msgs-dev libvisualization-msgs-dev
    libstd-srvs-dev libtf2-ros-dev librosbag-storage-dev python3-roslaunch)
  # What a script driving the node uses (and ros_recorded_sequence): roscore and
  # the command-line tools (ros-core), rosrun (rosbash), rospy and the Python
  # messages: 36 packages more, 2.3 MB.
  PACKAGES+=(ros-core rosbash python3-rospy python3-rostest python3-rostopic python3-rosbag python3-tf2-ros
    python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-std-srvs python3-trajectory-msgs
    python3-visualization-msgs python3-tf2-msgs python3-pil)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

BUILD_TYPE=${BUILD_TYPE:-Release}
# A unity build (CMake's UNITY_BUILD: each target's sources compiled eight to a
# compiler run, so the headers are parsed once per batch, not once per source)
# makes a fresh build about twice as fast. COEXPLORE_UNITY_BUILD=OFF compiles
# each source alone: slower from scratch, faster after an edit.
# COEXPLORE_PYTHON (AUTO, ON, OFF) is passed on when set; otherwise the build keeps its own.
cmake -S . -B build -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DCOEXPLORE_ROS="$COEXPLORE_ROS" \
  -DCMAKE_UNITY_BUILD="${COEXPLORE_UNITY_BUILD:-ON}" \
  ${COEXPLORE_PYTHON:+-DCOEXPLORE_PYTHON=$COEXPLORE_PYTHON} >/dev/null
cmake --build build -j"$(nproc)"
