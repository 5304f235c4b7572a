#!/usr/bin/env bash
# The layering rules of docs/architecture.md that a compiler does not check: which module may
# include which, which third-party headers stay inside which module, and that no public header
# carries a heavy third-party header. Usage: test_layering.sh SOURCE_DIR
set -uo pipefail
cd "$1" || exit 2
fail=0
problem() { echo "FAIL: $*"; fail=1; }

# Each library module and the modules it may include (besides itself).
declare -A may=(
  [core]=""
  [world]="core"
  [perception]="core"
  [kinematics]="core"
  [localization]="core"
  [control]="core"
  [inspection]="core"
  [planning]="core kinematics"
  [hal]="core kinematics control"
  [sim]="core world kinematics control planning perception localization hal"
  [mission]="core kinematics control planning perception localization inspection hal"
)
for module in "${!may[@]}"; do
  files=$(find "include/ara/$module" "src/$module" -type f \( -name '*.hpp' -o -name '*.cpp' \) 2>/dev/null)
  [ -z "$files" ] && continue
  while IFS= read -r line; do
    file=${line%%:*}
    used=$(sed -E 's/.*#include *"ara\/([a-z_]+)\/.*/\1/' <<<"$line")
    [ "$used" = "$module" ] && continue
    grep -qw -- "$used" <<<"${may[$module]}" || problem "$file ($module) includes ara/$used/, which $module may not (allowed: ${may[$module]:-nothing})"
  done < <(grep -HE '#include *"ara/[a-z_]+/' $files)
done

# Third-party headers that belong to one module only.
check_only() {  # check_only PATTERN DIR_REGEX WHAT
  local hits
  hits=$(grep -rlE --include="*.[ch]pp" --include="*.h" "#include *[<\"]$1" include src apps bench tests fuzz 2>/dev/null | grep -vE "$2" || true)
  [ -n "$hits" ] && problem "$3 is included outside its module:"$'\n'"$hits"
}
check_only 'mujoco' '^src/sim/' 'MuJoCo'
check_only 'torch/' '^src/inspection/' 'libtorch'
check_only '(ros|rosbag|tf2_ros)/' '^(ros|tests/ros)/' 'ROS'
check_only '(sim_avr|sim_elf|sim_irq|avr_uart|avr_adc|avr_ioport)\.h' '^tests/firmware/' 'simavr'
# The firmware: freestanding C++14 (avr-g++ 5.4 has no C++ library): its own headers, <stdint.h>,
# <stddef.h> and avr-libc's only; nothing of ours outside firmware/.
fw_bad=$(grep -rnE '#include' firmware | grep -vE '#include "([a-z_0-9]+|ara_fw/[a-z_0-9]+)\.hpp"|#include <(stdint|stddef)\.h>|#include <(util|avr)/[a-z_0-9]+\.h>' || true)
[ -n "$fw_bad" ] && problem "the firmware includes what avr-g++ 5.4 does not have or what is not its own:"$'\n'"$fw_bad"
# Public headers stay light: no heavy third-party header in include/ara (build time on 2 cores).
heavy=$(grep -rlE '#include *<(pcl|torch|ompl|fcl|embree3|opencv2|kdl|urdf|mujoco|ros)' include 2>/dev/null || true)
[ -n "$heavy" ] && problem "a public header includes a heavy third-party header:"$'\n'"$heavy"

[ $fail -eq 0 ] && echo "layering: every module includes only what docs/architecture.md allows"
exit $fail
