#!/usr/bin/env bash
# What recording a mission's ROS topics costs, side by side on the same mission: `ara mission` on
# the paper's two slabs for 60 s of robot time, without and with --bag, alternated N times (default
# 3); prints the medians, their ratio and the bag's size. Then the live perception node's latency
# from tests/ros/test_ros_live.sh. A measurement, not a test. Usage: scripts/bench-ros.sh [N]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-3}
build=${ARA_BUILD_DIR:-build}
ara=$build/bin/ara
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
plain=() bagged=()
for i in $(seq "$n"); do
  "$ara" --json mission --world worlds/two_slabs.yaml --max-time 60 --out "$work/p$i" > "$work/p$i.json" 2> /dev/null
  plain+=("$(jq .wall_time_s "$work/p$i.json")")
  "$ara" --json mission --world worlds/two_slabs.yaml --max-time 60 --out "$work/b$i" --bag "$work/b$i.bag" > "$work/b$i.json" 2> /dev/null
  bagged+=("$(jq .wall_time_s "$work/b$i.json")")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
mp=$(median "${plain[@]}" | xargs printf '%.2f') mb=$(median "${bagged[@]}" | xargs printf '%.2f')
frames=$(jq .frames "$work/b1.json")
size=$(du -m "$work/b1.bag" | cut -f1)
echo "ara mission, 60 s of robot time, $frames camera frames, median of $n:"
echo "  without --bag ${mp} s wall, with --bag ${mb} s wall: ratio $(awk -v a="$mb" -v b="$mp" 'BEGIN {printf "%.2f", a / b}'); bag ${size} MB (LZ4)"
t0=$(date +%s.%N)
"$ara" --json perceive --bag "$work/b1.bag" > "$work/perceive.json" 2> /dev/null
t1=$(date +%s.%N)
echo "  ara perceive --bag: $(jq .clouds "$work/perceive.json") clouds, perception $(jq '.mean_ms * 100 | round / 100' "$work/perceive.json") ms each," \
     "$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}') s in all (bag reading and start-up included)"
echo "live (tests/ros/test_ros_live.sh):"
bash tests/ros/test_ros_live.sh "$build" "$build/tests/test_ros_live" 2>&1 | grep -E "measure|PASSED|FAILED"
