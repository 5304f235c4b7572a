#!/usr/bin/env bash
# Installs every Debian 12 package ara_control builds, tests or runs with. Idempotent: when all
# packages are present it changes nothing and does not touch the network.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  jq                     # the tests read the program's JSON
  libeigen3-dev          # geometry
  libyaml-cpp-dev        # config and world files
  libspdlog-dev libfmt-dev
  libcli11-dev           # the ara program
  nlohmann-json3-dev     # --json output
  libpcl-dev             # point clouds, PCD io, baseline filters and RANSAC
  libembree-dev          # ray casting for the simulated RGB-D camera
  libopencv-dev libopencv-contrib-dev   # images, PNG io, ArUco dictionaries
  liburdfdom-dev         # the robot model (URDF)
  liborocos-kdl-dev      # baseline inverse kinematics
  libfcl-dev             # collision checking for jump planning
  libompl-dev            # RRT-Connect for jump planning
  libmujoco-dev          # physics of the simulated robot (ara::sim)
  libtorch-dev           # the inspection CNN (CPU)
  gcc-avr avr-libc binutils-avr   # the firmware image (ATmega2560)
  simavr libsimavr-dev   # the image in the loop (its C API)
  libelf-dev             # libsimavr reads the image with libelf
  libgtest-dev libgmock-dev libbenchmark-dev
  # ROS 1 (Debian packages it; no ROS 2): the adapters in ros/, built when these are present
  # (cmake/ara_ros.cmake; the core builds without them: -DARA_ROS=OFF).
  libroscpp-dev librosbag-dev libtf2-ros-dev libtf2-msgs-dev libros-rosgraph-msgs-dev
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev libvisualization-msgs-dev
  python3-gencpp python3-genmsg ros-std-msgs ros-geometry-msgs ros-trajectory-msgs   # ara_msgs' generation
  python3-roslaunch python3-rosmaster python3-rosparam python3-rosbag python3-rostopic python3-rosservice python3-rosnode
  python3-roslib rospack-tools rosbash ros-robot-state-publisher rviz
)
packages+=("$@")  # what a script needs besides (scripts/fuzz.sh: the clang toolchain)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
