#!/usr/bin/env bash
# The ROS adapters against the real thing: a roscore on a free port, sim.launch (robot_state_publisher,
# ara_perception, ara_planner, ara_mission recording a bag; no RViz), then test_ros_live's checks.
# Usage: test_ros_live.sh BUILD_DIR TEST_BINARY
set -euo pipefail
build=$1 client=$2
work=$(mktemp -d)
port=$((20000 + RANDOM % 20000))
# shellcheck source=/dev/null
source "$(dirname "$0")/../../scripts/ros-env.sh" "$build"
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/log
export ARA_TEST_BAG=$work/mission.bag
pids=()  # each started with setsid: its own process group, the nodes roslaunch starts included
cleanup() {
  for p in "${pids[@]}"; do kill -INT -- "-$p" 2>/dev/null || true; done
  for _ in $(seq 150); do  # roslaunch takes a few seconds to stop its nodes
    alive=0
    for p in "${pids[@]}"; do kill -0 -- "-$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -9 -- "-$p" 2>/dev/null || true; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
# Both launch files parse and name their nodes (nodes.launch is not started here).
roslaunch --nodes ara_ros nodes.launch | sort | tr '\n' ' ' | grep -q "/ara_perception /ara_planner" || { echo "nodes.launch does not start ara_perception and ara_planner"; exit 1; }
roslaunch --nodes ara_ros sim.launch rviz:=true | grep -q /rviz || { echo "sim.launch does not start rviz"; exit 1; }
setsid roscore -p "$port" > "$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam get /rosdistro > /dev/null 2>&1 && break; sleep 0.2; done
rosparam get /rosdistro > /dev/null || { echo "roscore did not start"; cat "$work/roscore.log"; exit 1; }
# 30 s of robot time at 2x real time: long enough to check the live topics, short enough for CI.
setsid roslaunch ara_ros sim.launch rviz:=false realtime:=2 max_time:=30 bag:="$ARA_TEST_BAG" > "$work/launch.log" 2>&1 &
pids+=($!)
if ! "$client"; then
  echo "--- roslaunch log"; tail -50 "$work/launch.log"
  exit 1
fi
