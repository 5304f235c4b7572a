# libFuzzer targets, one per parser of outside input (docs/fuzzing.md). Built with ARA_FUZZ=ON (the
# top level then instruments every library for coverage, ASan and UBSan) by scripts/fuzz.sh, which
# runs every fuzz_*.cpp here on its corpus in corpus/<name>/.
function(ara_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS} ara_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set_property(GLOBAL APPEND PROPERTY ara_fuzz_targets fuzz_${name})
endfunction()

ara_fuzz_target(pcd DEPS ara::core PkgConfig::PCL_IO)
ara_fuzz_target(world DEPS ara::world)
ara_fuzz_target(camera_config DEPS ara::world)
ara_fuzz_target(robot_config DEPS ara::core)
ara_fuzz_target(perception_config DEPS ara::perception)
ara_fuzz_target(urdf DEPS ara::kinematics)
ara_fuzz_target(marker_map DEPS ara::localization)
ara_fuzz_target(camera_info DEPS ara::localization)
ara_fuzz_target(pose DEPS ara_cli)
# The fault text's parser alone: the rest of ara::sim needs MuJoCo, OMPL and Embree.
ara_fuzz_target(fault SOURCES ${PROJECT_SOURCE_DIR}/src/sim/fault.cpp DEPS ara::hal fmt::fmt)
# The header's parser alone: the rest of ara::inspection needs libtorch.
# The serial protocol: the firmware core, freestanding, host-built.
ara_fuzz_target(frame DEPS ara::firmware_core ara::core)  # ara::core: fuzz_input.hpp's InputError
ara_fuzz_target(model_header SOURCES ${PROJECT_SOURCE_DIR}/src/inspection/model_header.cpp DEPS ara::core fmt::fmt)

get_property(targets GLOBAL PROPERTY ara_fuzz_targets)
add_custom_target(fuzz_all DEPENDS ${targets})
