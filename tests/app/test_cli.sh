#!/usr/bin/env bash
# The `ara` program's contract: exit codes (0 ok, 2 bad input or usage), JSON on stdout, messages on
# stderr that name the problem. Usage: test_cli.sh ARA SOURCE_DIR
set -u
ara="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

expect() {  # expect NAME WANT_RC GREP_PATTERN(stdout+stderr) -- command...
  local name="$1" want="$2" pattern="$3"
  shift 4
  local output rc
  output=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -eq "$want" ] && grep -q -- "$pattern" <<<"$output"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $name: exit $rc (want $want), output:"
    echo "$output" | head -5
  fi
}

expect version 0 "ara 0.1.0" -- "$ara" --version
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

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
