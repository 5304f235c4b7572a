#!/usr/bin/env bash
# The `ara` program's contract: exit codes (0 ok, 2 bad input or usage), JSON on stdout, messages on
# stderr that name the problem. Usage: test_cli.sh ARA SOURCE_DIR
set -u
ara="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=expect.sh
. "$(dirname "$0")/expect.sh"

expect_jq() {  # expect_jq NAME JQ_FILTER JSON_FILE: the filter holds (jq -e) on the file's JSON
  if jq -e "$2" "$3" >/dev/null 2>&1; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $1: $2 does not hold on:"
    head -c 600 "$3"
    echo
  fi
}
abs='def abs: if . < 0 then -. else . end;'  # jq 1.6 has no abs

expect version 0 "ara 0.1.0" -- "$ara" --version
expect json-after-verb 0 '"pose":\[' -- "$ara" fk --q 0 0 0 0 0 0 --json --urdf "$src/models/ara.urdf"
expect help 0 "render" -- "$ara" --help
expect no-verb 2 "" -- "$ara"
expect unknown-verb 2 "" -- "$ara" fly
expect render-ok 0 '"valid_points":' -- "$ara" --json render --world "$src/worlds/two_slabs.yaml" --view robot_floor --out "$tmp/a.pcd" --rgb "$tmp/a.png" --labels "$tmp/l.png"
[ -s "$tmp/a.pcd" ] && [ -s "$tmp/a.png" ] && [ -s "$tmp/l.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL render wrote no files"; }
expect render-camera 0 '"width":640' -- "$ara" --json render --world "$src/worlds/girder.yaml" --camera 0 0 0.5 1 0 0 0 --out "$tmp/b.pcd" --format ascii
expect bad-pose-count 2 "" -- "$ara" render --world "$src/worlds/girder.yaml" --camera 0 0 0.5 1 0 0 --out "$tmp/c.pcd"
expect bad-pose-nan 2 "not finite" -- "$ara" render --world "$src/worlds/girder.yaml" --camera 0 nan 0.5 1 0 0 0 --out "$tmp/c.pcd"
expect bad-quat 2 "zero norm" -- "$ara" render --world "$src/worlds/girder.yaml" --camera 0 0 0.5 0 0 0 0 --out "$tmp/c.pcd"
expect missing-world 2 "cannot open file" -- "$ara" render --world "$tmp/none.yaml" --view x --out "$tmp/c.pcd"
expect unknown-view 2 "no view named 'x'" -- "$ara" render --world "$src/worlds/girder.yaml" --view x --out "$tmp/c.pcd"
printf 'members:\n  - name: a\n    pose: {xyz: [0, 0, 0]}\n    outline: [[0, 0], [1, 1], [1, 0], [0, 1]]\n    thickness: 0.01\n' > "$tmp/bow.yaml"
expect bad-world 2 "member 'a': outline is not simple" -- "$ara" world --world "$tmp/bow.yaml"
expect bad-format 2 "not ascii, binary" -- "$ara" render --world "$src/worlds/girder.yaml" --view overview --out "$tmp/c.pcd" --format xml
expect unwritable 2 "cannot write" -- "$ara" render --world "$src/worlds/girder.yaml" --view overview --out /nonexistent/dir/c.pcd
expect world-json 0 '"views":\["robot_floor"' -- "$ara" --json world --world "$src/worlds/two_slabs.yaml"
expect bench 0 '"median_ms":' -- "$ara" --json bench render --frames 2 --members 3
expect bench-bad 2 "" -- "$ara" bench render --frames 0
expect bench-none 2 "A subcommand is required" -- "$ara" bench
expect control-none 2 "A subcommand is required" -- "$ara" control

# ara perceive: the JSON contract, from a world and from a PCD, and bad input.
ex="0.10 0 0.55 -0.6532815 0.6532815 -0.2705981 0.2705981"
expect perceive-world 0 '"mode":"mobile"' -- "$ara" --json perceive --world "$src/worlds/two_slabs.yaml" --view robot_floor --robot "$src/config/robot.yaml" --viz "$tmp/v.png"
[ -s "$tmp/v.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL perceive wrote no --viz"; }
expect perceive-json-keys 0 '"paper":{"area_available"' -- "$ara" --json perceive --world "$src/worlds/two_slabs.yaml" --view robot_wall --extrinsics $ex
"$ara" render --world "$src/worlds/girder.yaml" --view robot_step --out "$tmp/step.pcd" 2>/dev/null
expect perceive-pcd 0 '"mode":"inchworm"' -- "$ara" --json perceive "$tmp/step.pcd" --extrinsics $ex --roi-z 0.45 1.0
expect perceive-roi-bad 2 "pass_min" -- "$ara" perceive "$tmp/step.pcd" --extrinsics $ex --roi-z 1.0 0.5
# Without --extrinsics the mount (and the footprint) come from the robot file, the shipped one by default.
expect perceive-default-robot 0 '"mode":"inchworm"' -- env -C / "$ara" --json perceive "$tmp/step.pcd"
printf 'perception:\n  footing: {length: 0.3}\n' >"$tmp/footprint.yaml"
expect perceive-footprint-is-a-robot-fact 2 "robot.foot_footprint in config/robot.yaml" -- "$ara" perceive "$tmp/step.pcd" --config "$tmp/footprint.yaml"
expect perceive-nan-extrinsics 2 "not finite" -- "$ara" perceive "$tmp/step.pcd" --extrinsics 0 0 nan 0 0 0 1
printf 'not a pcd\n' > "$tmp/bad.pcd"
expect perceive-garbage 2 "not a PCD file" -- "$ara" perceive "$tmp/bad.pcd" --extrinsics $ex
head -c 400 "$tmp/step.pcd" > "$tmp/trunc.pcd"
expect perceive-truncated 2 "truncated" -- "$ara" perceive "$tmp/trunc.pcd" --extrinsics $ex
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n' > "$tmp/empty.pcd"
expect perceive-empty 0 '"mode":"none"' -- "$ara" --json perceive "$tmp/empty.pcd" --extrinsics $ex
printf 'perceptoin:\n  planes: {max_planes: 3}\n' >"$tmp/typo.yaml"
expect perceive-config-unknown-section 2 "typo.yaml:1:1: top level: unknown key 'perceptoin'" -- "$ara" perceive "$tmp/step.pcd" --extrinsics $ex --config "$tmp/typo.yaml"
printf 'perception:\n  preprocess: {pass_min: 0.45, pass_max: 0.46}\n' >"$tmp/band.yaml"
expect perceive-config-takes-effect 0 '"mode":"none"' -- "$ara" --json perceive "$tmp/step.pcd" --extrinsics $ex --config "$tmp/band.yaml"
expect eval 0 '"decision_accuracy"' -- env -C / "$ara" --json eval perception  # the default --robot, found from the program
expect bench-perception 0 '"pixel_stride":2' -- "$ara" --json bench perception --frames 2 --repeats 1 --robot "$src/config/robot.yaml"

# ara config: every knob with its default and unit; the shipped config/*.yaml are the code's defaults;
# --config overrides any of them, strictly, on every verb.
mkdir "$tmp/nodata"
sections=$(ARA_DATA_DIR="$tmp/nodata" "$ara" --json config print --robot "$src/config/robot.yaml" | jq -r '[.parameters[].key | split(".")[0]] | unique | map(select(. != "robot")) | join(" ")')
[ "$(echo "$sections" | wc -w)" -eq 9 ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL config sections: $sections"; }
# The robot's facts are listed too, from the robot file (the shipped one by default).
expect config-robot 0 'robot.foot_footprint = \[0.28, 0.24\]  *\[m\]' -- "$ara" config print robot
for s in $sections; do
  if ARA_DATA_DIR="$tmp/nodata" "$ara" config print "$s" --yaml | cmp -s - "$src/config/$s.yaml"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAIL config/$s.yaml is not the code's defaults (scripts/write-config.sh writes it)"
  fi
done
printf 'kinematics:\n  ik: {max_attempts: 7}\n' >"$tmp/ik.yaml"
expect config-override 0 'kinematics.ik.max_attempts = 7 .*\(default 500\)' -- "$ara" config print kinematics --config "$tmp/ik.yaml"
printf 'kinematics:\n  ik: {max_attempts: many}\n' >"$tmp/ik_bad.yaml"
expect config-bad-type 2 "ik_bad.yaml:2:.*kinematics.ik.max_attempts: expected a number" -- "$ara" config print --config "$tmp/ik_bad.yaml"
printf 'kinematics:\n  ik: {max_attempts: -3}\n' >"$tmp/ik_neg.yaml"
expect config-invalid 2 "max_attempts" -- "$ara" ik --target $ex --config "$tmp/ik_neg.yaml"
expect config-no-section 2 "no section 'foo'" -- "$ara" config print foo
for verb in world render perceive localize "control track" "control magnet" fk ik plan-jump sim "bench render" "bench perception" \
  "bench ik" "bench jump" "bench sim" "eval perception" "config print" mission train segment defect-map make-seg-data eval-seg "bench segment"; do
  # shellcheck disable=SC2086
  if "$ara" $verb --help 2>&1 | grep -q -- "--config FILE"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL ara $verb has no --config"; fi
done

# ara fk / ik: a pose from FK is solved back; bad targets are refused.
pose="-0.15470731589246356 -0.12249845916984514 0.6705426906980586 -0.7778572772561528 -0.2899242910410039 -0.5505785183760715 0.08800714054453694"
# At q = 0 foot B is at (-0.1550484, 0, 0.7123309), turned Ry(-0.785839) Rx(pi), quaternion
# (cos(-0.3929195), 0, -sin(-0.3929195), 0) = (0.9237952, 0, 0.3828871, 0) up to sign: models/ara.urdf's
# offsets and fixed pitches added up by hand (test_kinematics.cpp, ForwardAtPosesWorkedOutOnPaper).
"$ara" --json fk --q 0 0 0 0 0 0 --urdf "$src/models/ara.urdf" >"$tmp/fk0.json" 2>/dev/null
expect_jq fk "$abs"' .pose as $p | [$p[0] + 0.1550484, $p[1], $p[2] - 0.7123309, ($p[3] | abs) - 0.9237952, $p[4],
  ($p[5] | abs) - 0.3828871, $p[6]] | map(abs) | max < 1e-6 and $p[3] * $p[5] > 0' "$tmp/fk0.json"
# IK's answer, put through FK, is the target (position to 1e-5 m, the quaternions equal up to sign).
"$ara" --json ik --target $pose --urdf "$src/models/ara.urdf" >"$tmp/ik.json" 2>/dev/null
expect_jq ik-ok '.status == "ok"' "$tmp/ik.json"
"$ara" --json fk --q $(jq -r '.solutions[0].q | map(tostring) | join(" ")' "$tmp/ik.json" 2>/dev/null) --urdf "$src/models/ara.urdf" >"$tmp/ik_fk.json" 2>/dev/null
target_json="[${pose// /,}]"
expect_jq ik-ok-fk "$abs"' .pose as $p | '"$target_json"' as $t | ([range(3)] | map($p[.] - $t[.]) | map(. * .) | add | sqrt) < 1e-5
  and ([range(3; 7)] | map($p[.] * $t[.]) | add | abs) > 1 - 1e-9' "$tmp/ik_fk.json"
# The searches are bounded by their attempts; the wall-clock safety net (1 s by default) is not what
# these test, and an unreachable target runs all 500 attempts: under the sanitizers, beside other
# tests, that took more than 1 s (a CI rehearsal, 2026-12-25), so the net is set far out here.
expect ik-all 0 '"solutions":\[{' -- "$ara" --json ik --target $pose --all --timeout-ms 120000 --urdf "$src/models/ara.urdf"
expect ik-unreachable 0 '"status":"unreachable"' -- "$ara" --json ik --target 2 0 0 0 0 0 1 --timeout-ms 120000 --urdf "$src/models/ara.urdf"
expect ik-non-unit 2 "not 1" -- "$ara" ik --target 0.3 0 0.2 0 0 0 2 --urdf "$src/models/ara.urdf"
expect ik-nan 2 "not finite" -- "$ara" ik --target 0.3 nan 0.2 0 0 0 1 --urdf "$src/models/ara.urdf"
expect ik-standing 2 "must be a or b" -- "$ara" ik --target $pose --standing c --urdf "$src/models/ara.urdf"
expect ik-bad-urdf 2 "cannot open" -- "$ara" ik --target $pose --urdf "$tmp/none.urdf"
expect bench-ik 0 '"kdl_restarts"' -- "$ara" --json bench ik --count 20 --urdf "$src/models/ara.urdf"

# ara localize: a rendered view of the two slabs with its marker map; an image without a marker.
expect marker-map 0 "2 members" -- "$ara" world --world "$src/worlds/two_slabs.yaml" --write-marker-map "$tmp/map.yaml"
"$ara" render --world "$src/worlds/two_slabs.yaml" --view robot_floor --out "$tmp/f.pcd" --rgb "$tmp/f.png" 2>/dev/null
expect localize-ok 0 '"status":"ok"' -- "$ara" --json localize "$tmp/f.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
expect localize-pose 0 '"base_pose":{"orientation_xyzw":\[' -- "$ara" --json localize "$tmp/f.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
# robot_floor puts the base at the world's origin facing +x (worlds/two_slabs.yaml), $ex is its mount:
# the pose within the 5 mm and 1 deg of docs/localization.md's goal (|qw| >= cos(0.5 deg) = 0.999962).
"$ara" --json localize "$tmp/f.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex >"$tmp/loc.json" 2>/dev/null
expect_jq localize-truth "$abs"' .base_pose | (.position | map(. * .) | add | sqrt) < 0.005 and (.orientation_xyzw[3] | abs) >= 0.999962' "$tmp/loc.json"
"$ara" render --world "$src/worlds/two_slabs.yaml" --view robot_wall --out "$tmp/w.pcd" --rgb "$tmp/w.png" 2>/dev/null
expect localize-none 0 '"status":"no_marker"' -- "$ara" --json localize "$tmp/w.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
expect localize-bad-intrinsics 2 "fx" -- "$ara" localize "$tmp/f.png" --intrinsics -1 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
expect localize-no-image 2 "unreadable" -- "$ara" localize "$tmp/none.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
# --camera-info: a ROS camera_info YAML of the same (ideal) camera gives the same pose; a fisheye
# model, a calibration of another size, and both forms at once are refused.
cat >"$tmp/cam.yaml" <<'CAM'
image_width: 640
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [570.3, 0, 319.5, 0, 570.3, 239.5, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
CAM
"$ara" --json localize "$tmp/f.png" --camera-info "$tmp/cam.yaml" --map "$tmp/map.yaml" --extrinsics $ex >"$tmp/loc_info.json" 2>/dev/null
expect_jq localize-camera-info "$abs"' .base_pose | (.position | map(. * .) | add | sqrt) < 0.005' "$tmp/loc_info.json"
sed 's/plumb_bob/equidistant/' "$tmp/cam.yaml" >"$tmp/cam_fisheye.yaml"
expect localize-fisheye 2 "equidistant" -- "$ara" localize "$tmp/f.png" --camera-info "$tmp/cam_fisheye.yaml" --map "$tmp/map.yaml" --extrinsics $ex
sed 's/image_width: 640/image_width: 1280/' "$tmp/cam.yaml" >"$tmp/cam_big.yaml"
expect localize-size 2 "1280x480" -- "$ara" localize "$tmp/f.png" --camera-info "$tmp/cam_big.yaml" --map "$tmp/map.yaml" --extrinsics $ex
expect localize-both 2 "excludes" -- "$ara" localize "$tmp/f.png" --camera-info "$tmp/cam.yaml" --intrinsics 570.3 570.3 319.5 239.5 --map "$tmp/map.yaml" --extrinsics $ex
expect localize-neither 2 "--intrinsics or --camera-info" -- "$ara" localize "$tmp/f.png" --map "$tmp/map.yaml" --extrinsics $ex
expect localize-bad-map 2 "missing required key 'pose'" -- "$ara" localize "$tmp/f.png" --intrinsics 570.3 570.3 319.5 239.5 --map "$src/worlds/girder.yaml" --extrinsics $ex

# ara sim: the MuJoCo robot. Parked on the wall slab it holds; released it falls; the drive fits the
# floor slab (1.2 m: 0.58 m of room); bad faults and scenarios are errors that name them.
"$ara" --json sim --world "$src/worlds/two_slabs.yaml" --scenario park-wall --duration 2 >"$tmp/park.json" 2>/dev/null
expect_jq sim-park '.status == "held" and .fell == false and (.max_displacement_mm | all(. < 1)) and .sim_time_s > 2.9
  and .realtime_factor > 0 and (.events | length >= 1)' "$tmp/park.json"
"$ara" --json sim --world "$src/worlds/two_slabs.yaml" --scenario park-wall --duration 2 --switch-at 0.2 >"$tmp/release.json" 2>/dev/null
expect_jq sim-release '.status == "fell" and .fell and .fall.time_s > 1.2 and .fall.time_s < 1.7 and (.fall.cause | length > 0)' "$tmp/release.json"
"$ara" --json sim --world "$src/worlds/two_slabs.yaml" --scenario drive >"$tmp/drive.json" 2>/dev/null
expect_jq sim-drive '.status == "completed" and (.drive.commanded_m - 0.58 | fabs) < 0.01 and .drive.odometry_error_mm < 5' "$tmp/drive.json"
# ara mission: the executive on the MuJoCo robot completes the two slabs (floor, jump, wall) without
# falling; the report names both members and the pictures and the video are written.
"$ara" --json mission --world "$src/worlds/two_slabs.yaml" --out "$tmp/mission" --threads 1 >"$tmp/mission.json" 2>/dev/null
expect_jq mission '.status == "completed" and .fell == false and (.members | length == 2)
  and .jumps.succeeded == 1 and .sim_time_s > 5 and (.events | length > 5) and .localization_error_mm.median < 20' "$tmp/mission.json"
[ -s "$tmp/mission/report.json" ] && [ -s "$tmp/mission/top.png" ] && [ -s "$tmp/mission/oblique.png" ] && [ -s "$tmp/mission/timeline.png" ] \
  && [ -s "$tmp/mission/storyboard_jump1.png" ] && [ "$(head -c 8 "$tmp/mission/mission.mp4" | tail -c 4)" = "ftyp" ] \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL mission wrote no report or pictures"; }
expect mission-no-world 2 "give --world, --generated or --batch" -- "$ara" mission --out "$tmp/mission_none"
"$ara" --json mission --generated 2 --out "$tmp/mission_gen" --threads 1 >"$tmp/mission_gen.json" 2>/dev/null
expect_jq mission-generated '.world == "generated 2" and .fell == false and (.members | length == 2) and .jumps.attempted >= 1' "$tmp/mission_gen.json"
expect mission-generated-and-world 2 "excludes" -- "$ara" mission --generated 2 --world "$src/worlds/two_slabs.yaml" --out "$tmp/mission_none"
expect mission-goal-bad 2 "the goal 'nowhere' is not a member of the world (floor_slab, wall_slab)" -- "$ara" mission --world "$src/worlds/two_slabs.yaml" --out "$tmp/mission_bad" --goal nowhere --threads 1
expect sim-fault-bad 2 "is not a foot" -- "$ara" sim --world "$src/worlds/two_slabs.yaml" --fault magnet_weak:c
expect sim-scenario-bad 2 "unknown scenario 'fly'" -- "$ara" sim --world "$src/worlds/two_slabs.yaml" --scenario fly
expect sim-mjcf 0 "held" -- "$ara" sim --world "$src/worlds/two_slabs.yaml" --duration 0.5 --mjcf "$tmp/ara.xml"
expect sim-mjcf-content 0 '<freejoint name="root"/>' -- cat "$tmp/ara.xml"
expect bench-sim 0 '"physics_rtf"' -- "$ara" --json bench sim --repeats 1

# ara control track / bench control.
expect track 0 '"rms_mm":' -- "$ara" --json control track --path arc --controller kanayama --plot "$tmp/t.png"
[ -s "$tmp/t.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL track wrote no --plot"; }
expect track-bad-path 2 "unknown path 'zigzag'" -- "$ara" control track --path zigzag
expect track-bad-controller 2 "unknown controller" -- "$ara" control track --controller pure-pursuit
expect bench-control 0 '"fault_detect_ms":' -- "$ara" --json bench control
expect magnet-lift 0 '"final_status":"untouched"' -- "$ara" --json control magnet --from touched --to untouched --plot "$tmp/m.png"
[ -s "$tmp/m.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL magnet wrote no --plot"; }
expect magnet-touch 0 '"final_status":"touched"' -- "$ara" --json control magnet --from untouched --to touched
expect magnet-bad 2 "unknown magnet mode 'half'" -- "$ara" control magnet --from half --to touched

# ara plan-jump: the paper's experiment, floor slab to the wall slab; an off-surface pose; unreachable.
expect plan-jump 0 '"status":"jumped"' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-phases 0 '"phases":\["mobile","securing_standing"' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-off 2 "not on any member" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0.3 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
# Unreachable: foot B's sole at (0.8, -0.25, 0.58) on the wall puts j6 0.163 m off the wall, at
# (0.637, -0.25, 0.58); j1 is 0.163 m above foot A's sole, at (0.45, 0, 0.163): 0.521 m apart, more
# than the 0.500 m of links between them (0.089 + 0.085 + 0.15212 + 0.085 + 0.089). No IK reaches it.
"$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf" >"$tmp/unreachable.json" 2>/dev/null
expect_jq plan-jump-unreachable '.status == "holding" and .landing_status == "unreachable" and .landed == -1 and (.landing | length) == 1
  and .landing[0].status == "unreachable"
  and (.landing[0].reason | startswith("unreachable: no IK solution for the landing pose"))' "$tmp/unreachable.json"
# Several targets: the unreachable first one is rejected with its reason, the second is landed on; the phases come from the executor.
expect plan-jump-two 0 '"landed":1' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
# Every number plan-jump prints is finite (NaN prints as null) and of its size: the follower's target
# 7 numbers with a unit quaternion, every trajectory sample 6 joint angles within a turn.
numbers_ok='(.follower_target | length == 7 and all(type == "number" and fabs <= 10))
  and (.follower_target[3:7] | map(. * .) | add | . > 0.999999 and . < 1.000001)
  and ([.trajectory[], .follower_trajectory[]] | length > 10 and all(.q | length == 6 and all(type == "number" and fabs <= 3.2)))
  and ([.trajectory[], .follower_trajectory[]] | all(.t | type == "number" and . >= 0 and . < 1000))
  and ([.. | nulls] | length == 0) and ([.. | numbers | select(fabs > 1e6)] | length == 0)'
if "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 \
  --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 2>/dev/null | jq -e "$numbers_ok" >/dev/null; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL plan-jump-numbers: a number is not finite or an array has the wrong size"
fi
expect plan-jump-reason 0 '"status":"unreachable"' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-follower 0 '"name":"follower"' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
# The follower ends in the mobile configuration, foot B's frame this time: T_footB_footA = mobile^-1 =
# (Translation(-0.30, 0, 0) Rz(pi))^-1 = Rz(-pi) Translation(0.30, 0, 0): at (-0.30, 0, 0), quaternion (0, 0, -1, 0) up to sign.
"$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf" >"$tmp/jump.json" 2>/dev/null
expect_jq plan-jump-follower-target "$abs"' .follower_target as $p | ($p | length) == 7
  and ([$p[0] + 0.3, $p[1], $p[2], $p[3], $p[4], ($p[5] | abs) - 1, $p[6]] | map(abs) | max) < 1e-9' "$tmp/jump.json"
expect plan-jump-done 0 '"to_mobile","done"\]' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-none 0 '"final_phase":"holding"' -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
# No room for the follower: the mobile configuration puts foot A 0.30 m behind foot B along foot B's
# x, which the target's quaternion turns to the world's +y; landing at y = -0.12 (foot B's footprint,
# 0.28 m along y, is on the wall: y in [-0.26, 0.02]) leaves foot A's footprint centred at y = -0.42,
# reaching y = -0.56, beyond the wall's edge at y = -0.45.
"$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 -0.12 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf" >"$tmp/no_room.json" 2>/dev/null
expect_jq plan-jump-no-room '.status == "holding" and .landing_status == "no_landing" and .landing[0].status == "not_accepted" and .landed == -1
  and (.landing[0].reason | test("^the follower.s place \\(-0\\.30, -?0\\.00\\) in the landing foot.s frame is not on .wall_slab.$"))' "$tmp/no_room.json"
# No room for the standing foot's own mobile configuration: with foot A at x = -0.25, foot B's place
# 0.30 m behind it is at x = -0.55, off the floor slab (x in [-0.4, 0.8]); the jump never starts.
expect plan-jump-no-room-standing 0 "foot B's place in the mobile configuration (-0.30, 0.00) is not on 'floor_slab'.*\"status\":\"not_started\"" -- "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose -0.25 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-target-count 2 "7 numbers each" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --target 0.8 0.15 0.42 --urdf "$src/models/ara.urdf"
expect plan-jump-target-off 2 "target 1 is not on any member" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --target 0.5 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-target-nan 2 "not finite" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 nan 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf"
expect plan-jump-viz 0 "jumped" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf" --viz "$tmp/jump.png"
[ -s "$tmp/jump.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL plan-jump --viz wrote no image"; }
expect plan-jump-viz-bad 2 "cannot write image" -- "$ara" plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --urdf "$src/models/ara.urdf" --viz "$tmp/no/such/dir/jump.png"
expect bench-jump 0 '"plain_simplify_max":{' -- "$ara" --json bench jump --count 4 --urdf "$src/models/ara.urdf"

# Inspection: synthetic data, training (and resuming), scoring, inference, defect maps, bad input.
model="$src/models/segnet.pt"
expect seg-data 0 '"images":4' -- "$ara" --json make-seg-data --out "$tmp/seg" --count 4 --seed 5
[ -s "$tmp/seg/images/s5_00000.png" ] && [ -s "$tmp/seg/masks/s5_00003.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL make-seg-data wrote no pairs"; }
expect train 0 '"best_epoch":1' -- "$ara" --json train --data "$tmp/seg" --epochs 1 --width 2 --crop 64 64 --batch 2 --out "$tmp/m.pt" --threads 1
expect train-resume 0 '"epoch":2' -- "$ara" --json train --data "$tmp/seg" --epochs 1 --width 2 --crop 64 64 --batch 2 --out "$tmp/m2.pt" --resume "$tmp/m.pt.ckpt" --threads 1
expect train-resume-other-seed 2 "another seed or data set" -- "$ara" train --data "$tmp/seg" --epochs 1 --width 2 --out "$tmp/m3.pt" --resume "$tmp/m.pt.ckpt" --seed 9 --threads 1
expect train-bad-lr 2 "learning_rate" -- "$ara" train --data "$tmp/seg" --epochs 1 --lr -1 --out "$tmp/m3.pt"
expect eval-seg 0 '"images":4' -- "$ara" --json eval-seg --model "$tmp/m.pt" --data "$tmp/seg" --threads 1
expect eval-seg-shipped 0 '"iou":0.9' -- env -C / "$ara" --json eval-seg --data "$tmp/seg" --threads 1
expect segment 0 '"defect_fraction":' -- env -C / "$ara" --json segment "$tmp/seg/images/s5_00001.png" --out "$tmp/segout" --overlay --threads 1
[ -s "$tmp/segout/s5_00001_mask.png" ] && [ -s "$tmp/segout/s5_00001_overlay.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL segment wrote no mask/overlay"; }
printf 'not a model\n' > "$tmp/bad.pt"
expect segment-bad-model 2 "not a model file" -- "$ara" segment "$tmp/seg/images/s5_00001.png" --model "$tmp/bad.pt" --out "$tmp/segout"
expect segment-no-model 2 "no such model file" -- "$ara" segment "$tmp/seg/images/s5_00001.png" --model "$tmp/none.pt" --out "$tmp/segout"
expect segment-no-image 2 "unreadable image" -- "$ara" segment "$tmp/none.png" --model "$model" --out "$tmp/segout"
mkdir -p "$tmp/seg2" && cp -r "$tmp/seg/images" "$tmp/seg/masks" "$tmp/seg2/" && rm "$tmp/seg2/images/s5_00000.png" "$tmp/seg2/masks/s5_00000.png"
rm "$tmp/seg/masks/s5_00002.png"
expect eval-seg-missing-mask 2 "image without a mask" -- "$ara" eval-seg --model "$model" --data "$tmp/seg"
env -C / "$ara" --json defect-map --world "$src/worlds/two_slabs.yaml" --out "$tmp/maps" --threads 1 >"$tmp/maps.json" 2>/dev/null
# Against the truth by construction: worlds/two_slabs.yaml corrodes 25 % of floor_slab and 30 % of
# wall_slab (exact to a 2 mm cell). Every member is seen; the map's IoU is at least 0.9 (the shipped
# model's held-out IoU is 0.98, docs/inspection.md) and its corroded fraction within 2 points of the world's
# (the floor's decal hides 0.2 % of its face) and 1 point of the truth on the cells it scored.
expect_jq defect-map "$abs"' .members | map({(.member): .}) | add | . as $m
  | [["floor_slab", 0.25], ["wall_slab", 0.3]] | length == ($m | length) and all(.[]; . as [$name, $coverage] | $m[$name] as $x
  | $x.seen_fraction > 0.95 and $x.iou >= 0.9 and ($x.true_fraction - $coverage | abs) < 1e-3
  and ($x.estimated_fraction - $coverage | abs) < 0.02 and ($x.estimated_fraction - $x.true_fraction_seen | abs) < 0.01)' "$tmp/maps.json"
# The renderer's true masks mapped (--oracle): the projection's error alone, IoU at least 0.99.
env -C / "$ara" --json defect-map --world "$src/worlds/two_slabs.yaml" --oracle --threads 1 >"$tmp/oracle.json" 2>/dev/null
expect_jq defect-map-oracle "$abs"' .members | length == 2 and all(.[]; .iou >= 0.99 and (.estimated_fraction - .true_fraction_seen | abs) < 0.005)' "$tmp/oracle.json"
[ -s "$tmp/maps/floor_slab_map.png" ] && [ -s "$tmp/maps/wall_slab_truth.png" ] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL defect-map wrote no maps"; }
expect log-level-before-verb 0 '"images":3' -- "$ara" --log-level warn --json eval-seg --model "$model" --data "$tmp/seg2" --threads 1
cp "$ara" "$tmp/ara-alone"
expect no-ara-inspection 1 "cannot run" -- "$tmp/ara-alone" train --data "$tmp/seg" --out "$tmp/x.pt"
expect bench-segment 0 '"threads":1' -- env -C / "$ara" --json bench segment --frames 2 --threads 1

# Defaults found from the program (build/share/ara), not the working directory: every verb with a
# default data file runs from / (eval and the inspection verbs above, these); a path given on the
# command line stays relative to the working directory.
expect default-fk 0 '"pose":\[' -- env -C / "$ara" --json fk --q 0 0 0 0 0 0
expect default-ik 0 '"status":"ok"' -- env -C / "$ara" --json ik --target $pose
expect default-plan-jump 0 '"status":"jumped"' -- env -C / "$ara" --json plan-jump --world "$src/worlds/two_slabs.yaml" --standing-foot-pose 0.45 0 0 0 0 0 1 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5
expect default-bench-jump 0 '"ours":{' -- env -C / "$ara" --json bench jump --count 2
expect default-bench-ik 0 '"kdl_restarts"' -- env -C / "$ara" --json bench ik --count 20
expect default-bench-perception 0 '"ratio"' -- env -C / "$ara" --json bench perception --frames 1 --repeats 1
expect explicit-relative 2 "models/ara.urdf: cannot open" -- env -C / "$ara" fk --q 0 0 0 0 0 0 --urdf models/ara.urdf
expect explicit-relative-ok 0 '"pose":\[' -- env -C "$src" "$ara" --json fk --q 0 0 0 0 0 0 --urdf models/ara.urdf
expect data-dir-override 2 "models/ara.urdf: no such data file; looked at $tmp/none/models/ara.urdf" -- env -C / ARA_DATA_DIR="$tmp/none" "$ara" fk --q 0 0 0 0 0 0

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
