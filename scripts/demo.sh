#!/usr/bin/env bash
# The README's main job on the embedded default data: the autonomous mission (ara mission) on each
# default world, its report and pictures in out/mission/<world>/; then each part on its own: renders
# of every named view, the switching decisions, a planned jump, the physics scenarios, inspection.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ara="${ARA_BUILD_DIR:-build}/bin/ara"
for world in worlds/*.yaml; do
  name=$(basename "$world" .yaml)
  echo "== mission on $name" >&2
  "$ara" mission --world "$world" --out "out/mission/$name"
done
out=out/demo
mkdir -p "$out"
for world in worlds/*.yaml; do
  name=$(basename "$world" .yaml)
  "$ara" world --world "$world"
  for view in $("$ara" world --world "$world" --list-views); do
    "$ara" render --world "$world" --view "$view" \
      --out "$out/${name}_${view}.pcd" --rgb "$out/${name}_${view}.png" --labels "$out/${name}_${view}_labels.png"
  done
  # The switching decision from the robot's own views (the paper's Fig. 11 and 12 as PNG).
  for view in $("$ara" world --world "$world" --list-views | grep '^robot_'); do
    echo "== $name / $view" >&2
    "$ara" perceive --world "$world" --view "$view" --robot config/robot.yaml \
      --viz "$out/${name}_${view}_decision.png"
  done
done
# An inch-worm jump in the paper's experiment: foot A on the floor slab, foot B onto the wall slab
# (the first candidate is out of reach and rejected), then foot A follows onto the wall.
echo "== two_slabs / jump from the floor slab to the wall slab" >&2
"$ara" plan-jump --world worlds/two_slabs.yaml --standing-foot-pose 0.45 0 0 0 0 0 1 \
  --target 0.8 -0.25 0.58 -0.5 -0.5 0.5 0.5 --target 0.8 0.15 0.42 -0.5 -0.5 0.5 0.5 --viz "$out/two_slabs_jump.png"
# The robot in physics (MuJoCo, docs/physics.md): parked on the wall slab on both untouched arrays,
# then the same jump executed through the hal, with its magnets, servos and contacts.
echo "== two_slabs / in physics: parked on the wall, and the jump through the hal" >&2
"$ara" sim --world worlds/two_slabs.yaml --scenario park-wall --duration 10 --plot "$out/sim_park_wall.png"
"$ara" sim --world worlds/two_slabs.yaml --scenario jump --plot "$out/sim_jump.png"
# Visual inspection with the shipped CNN (models/segnet.pt): the robot's view of the floor slab
# segmented, and a corrosion map of every member of each world against its true corrosion.
echo "== inspection: segmenting the robot's view, defect maps per member" >&2
"$ara" segment "$out/two_slabs_robot_floor.png" --out "$out/segmented" --overlay
for world in worlds/*.yaml; do
  "$ara" defect-map --world "$world" --out "$out/defect_maps/$(basename "$world" .yaml)"
done
echo "demo: the missions in out/mission/, and $(ls "$out" | wc -l) files of the parts in $out/"
