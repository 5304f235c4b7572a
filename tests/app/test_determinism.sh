#!/usr/bin/env bash
# Same input, same answer, at any load: runs the searches (IK, jump planning and execution, landing
# choice, perception, the planning test suite), the physics simulation and the mission once on a quiet machine and once beside two busy
# processes, and requires the JSON results to be identical, timings aside.
# Usage: test_determinism.sh ARA TEST_PLANNING SOURCE_DIR
set -u
ara="$1"
test_planning="$2"
src="$3"
tmp=$(mktemp -d)
busy=()
cleanup() {
  for p in "${busy[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT

urdf="$src/models/ara.urdf"
commands=(
  "plan-jump --world $src/worlds/two_slabs.yaml --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf $urdf"
  "plan-jump --world $src/worlds/two_slabs.yaml --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf $urdf --seed 7"
  "bench jump --count 4 --seed 3 --urdf $urdf"
  "ik --target 0.3 0.1 0.2 0 0 0 1 --all --urdf $urdf"
  "ik --target 2 0 0 0 0 0 1 --urdf $urdf"
  "bench ik --count 200 --seed 2 --urdf $urdf"
  "perceive --world $src/worlds/two_slabs.yaml --view robot_wall --robot $src/config/robot.yaml"
  "perceive --world $src/worlds/girder.yaml --view robot_step --robot $src/config/robot.yaml"
  "sim --world $src/worlds/two_slabs.yaml --scenario jump --urdf $urdf"
  "sim --world $src/worlds/two_slabs.yaml --scenario park-wall --duration 2 --switch-at 0.5 --fault sensor_stuck:b:left@0.2"
  "mission --world $src/worlds/two_slabs.yaml --out $tmp/mission --urdf $urdf --threads 1"
)
# Timings differ from run to run by nature: keys named ms or us or ending in _ms or _us, the simulation's
# and the mission's wall time, real-time factor and wall time by part, and the KDL-with-restarts row of bench ik, whose baseline protocol is a
# wall-clock budget (ours is bounded by attempts).
strip='walk(if type == "object" then with_entries(select(.key | test("(^|_)(ms|us)$|^wall_time_s$|^realtime_factor$|^wall_ms_by_part$") | not)) | del(.kdl_restarts) else . end)'

run_all() {  # run_all OUT_PREFIX
  local i=0 rc=0
  for c in "${commands[@]}"; do
    # shellcheck disable=SC2086
    "$ara" --json $c 2>/dev/null | jq -S "$strip" > "$1.$i.json" || { echo "FAIL: ara $c"; rc=1; }
    i=$((i + 1))
  done
  "$test_planning" --gtest_brief=1 > "$1.planning.log" 2>&1 || { echo "FAIL: test_planning ($1)"; tail -20 "$1.planning.log"; rc=1; }
  return $rc
}

failed=0
run_all "$tmp/quiet" || failed=$((failed + 1))
for _ in 1 2; do
  timeout 600 sh -c 'while :; do :; done' &
  busy+=($!)
done
run_all "$tmp/loaded" || failed=$((failed + 1))
for p in "${busy[@]}"; do kill "$p" 2>/dev/null; done
busy=()

passed=0
for i in "${!commands[@]}"; do
  if [ -s "$tmp/quiet.$i.json" ] && cmp -s "$tmp/quiet.$i.json" "$tmp/loaded.$i.json"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: ara ${commands[$i]}: the loaded run differs"
    diff "$tmp/quiet.$i.json" "$tmp/loaded.$i.json" | head -10
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
