#!/usr/bin/env bash
# ara mission --bag records a mission's topics; ara perceive --bag runs perception over its clouds,
# and refuses a topic that is not there (naming the ones that are) and a file that is not a bag.
set -uo pipefail
ara=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src" || exit 1
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
"$ara" --json mission --world worlds/two_slabs.yaml --max-time 20 --out "$work/m" --bag "$work/m.bag" > "$work/mission.json" 2> "$work/mission.err"
check "mission --bag ran" '[ -s "$work/m.bag" ] && jq -e ".sim_time_s > 19" "$work/mission.json" > /dev/null'
frames=$(jq .frames "$work/mission.json")
# Recording watches and changes nothing: the same mission without --bag gives the same report.
"$ara" --json mission --world worlds/two_slabs.yaml --max-time 20 --out "$work/m0" > "$work/plain.json" 2> /dev/null
same='del(.wall_time_s, .realtime_factor, .wall_ms_by_part)'
check "the report with --bag is the report without it (wall times aside)" 'jq -e ".sim_time_s > 19" "$work/plain.json" > /dev/null && [ "$(jq -cS "$same" "$work/mission.json")" = "$(jq -cS "$same" "$work/plain.json")" ]'

"$ara" --json perceive --bag "$work/m.bag" --topic /camera/depth/points > "$work/p.json" 2> "$work/p.err"
check "perceive --bag decided on every recorded frame ($frames)" '[ "$(jq .clouds "$work/p.json")" = "$frames" ] && [ "$frames" -gt 0 ]'
check "the first frames, on the floor slab, are mobile" '[ "$(jq -r ".frames[0].decision" "$work/p.json")" = mobile ]'
check "perceive --max-frames" '[ "$("$ara" --json perceive --bag "$work/m.bag" --max-frames 2 2>/dev/null | jq .clouds)" = 2 ]'
"$ara" perceive --bag "$work/m.bag" --topic /nope > /dev/null 2> "$work/e1"; rc=$?
check "an absent topic: exit 2 naming the bag's topics" '[ $rc -eq 2 ] && grep -q "/camera/depth/points (sensor_msgs/PointCloud2)" "$work/e1"'
echo "not a bag" > "$work/bad.bag"
"$ara" perceive --bag "$work/bad.bag" > /dev/null 2> "$work/e2"; rc=$?
check "not a bag: exit 2" '[ $rc -eq 2 ] && grep -q "cannot be read" "$work/e2"'
"$ara" mission --batch 2 --out "$work/b" --bag "$work/b.bag" > /dev/null 2> "$work/e3"; rc=$?
check "--bag with --batch: exit 2" '[ $rc -eq 2 ]'
[ $fail -eq 0 ] || { tail -5 "$work/mission.err" "$work/p.err"; }
exit $fail
