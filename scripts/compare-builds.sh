#!/usr/bin/env bash
# Two builds of ara on the same inputs: every deterministic output (missions, evaluations, tracking,
# magnet transitions, physics scenarios, IK, perception, jump planning) compared after the timings are
# stripped, then perception's speed against PCL, alternated. For a refactoring that must not change
# behaviour. Usage: scripts/compare-builds.sh OLD_ARA NEW_ARA [OUT_DIR]
# (an old build: git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release
#  && cmake --build /tmp/old/build --target ara ara-inspection)
set -u
old=$1
new=$2
src=$(cd "$(dirname "$0")/.." && pwd)
out=${3:-$(mktemp -d)}
mkdir -p "$out"
# Timings (keys ending in _ms or _s of wall time, rates, the CPU) differ run to run; status, outcome and
# reason are compared apart (older builds name some statuses differently).
strip='walk(if type == "object" then with_entries(select(.key | test("_ms$|^wall|realtime|^cpu$|^timing|^threads$|^status$|^outcome$|^reason$|^world$") | not)) else . end)'
run() {  # run NAME ARGS...: both binaries, JSON compared after stripping timings
  local name=$1; shift
  "$old" --json "$@" >"$out/$name.old.json" 2>/dev/null
  "$new" --json "$@" >"$out/$name.new.json" 2>/dev/null
  if [ ! -s "$out/$name.old.json" ] || [ ! -s "$out/$name.new.json" ]; then
    echo "EMPTY  $name (a run failed)"
  elif diff <(jq -S "$strip" "$out/$name.old.json") <(jq -S "$strip" "$out/$name.new.json") >/dev/null; then
    echo "same   $name"
  else
    echo "DIFFER $name"
  fi
}
run mission_two_slabs mission --world "$src"/worlds/two_slabs.yaml --out "$out"/m1 --threads 1
run mission_girder mission --world "$src"/worlds/girder.yaml --out "$out"/m2 --threads 1
run mission_gen7 mission --generated 7 --out "$out"/m3 --threads 1
run eval_perception eval perception
run eval_localization eval localization
for p in straight arc s-curve lawnmower; do run track_$p control track --path $p; run track_k_$p control track --path $p --controller kanayama; done
run magnet_down control magnet --from untouched --to touched
run magnet_up control magnet --from touched --to untouched
run sim_park sim --world "$src"/worlds/two_slabs.yaml --scenario park-wall --duration 3
run sim_drive sim --world "$src"/worlds/two_slabs.yaml --scenario drive --distance 0.3
run sim_jump sim --world "$src"/worlds/two_slabs.yaml --scenario jump
run ik ik --target -0.15470731589246356 -0.12249845916984514 0.6705426906980586 -0.7778572772561528 -0.2899242910410039 -0.5505785183760715 0.08800714054453694 --all
run perceive_floor perceive --world "$src"/worlds/two_slabs.yaml --view robot_floor
run perceive_wall perceive --world "$src"/worlds/two_slabs.yaml --view robot_wall
run bench_jump bench jump --count 20
# The statuses and reasons, compared apart (`outcome` was the scenarios' status until 2026-12-17).
for f in "$out"/*.old.json; do
  name=$(basename "$f" .old.json)
  o=$(jq -r '[(.status // .outcome // ""), (.reason // "")] | join(": ")' "$f" 2>/dev/null)
  n=$(jq -r '[(.status // ""), (.reason // "")] | join(": ")' "$out/$name.new.json" 2>/dev/null)
  [ "$o" = "$n" ] || [ -z "${o%%: }" ] || echo "status $name: '$o' -> '$n'"
done
# Speed: perception ours vs PCL, alternated, 3 runs each.
for i in 1 2 3; do
  "$old" --json bench perception --frames 8 --repeats 5 >"$out/bp_old_$i.json" 2>/dev/null
  "$new" --json bench perception --frames 8 --repeats 5 >"$out/bp_new_$i.json" 2>/dev/null
done
for v in old new; do
  for stride in 1 2; do
    echo "bench perception $v, pixel stride $stride: ours ms $(jq -s -c "[.[] | .rows[] | select(.pixel_stride == $stride) | .ours_total_ms]" "$out"/bp_${v}_*.json)," \
      "ratio to PCL $(jq -s -c "[.[] | .rows[] | select(.pixel_stride == $stride) | .ratio]" "$out"/bp_${v}_*.json)"
  done
done
