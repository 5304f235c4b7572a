# ara: every verb but inspection; ara-inspection: the inspection verbs (libtorch), which ara runs.
# ara_cli: the verbs' small helpers (options, output). ara_program: main's plumbing and the
# configuration, which validates the sections of the libraries every program links (mission and
# inspection are validated where they are used).
add_library(ara_cli STATIC cli.cpp)
target_link_libraries(ara_cli PUBLIC ara::core ara::world CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE fmt::fmt ara_warnings)
target_include_directories(ara_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_library(ara_program STATIC program.cpp config.cpp)
target_link_libraries(ara_program PUBLIC ara_cli ara::perception ara::control ara::kinematics ara::planning ara::localization ara::sim PRIVATE fmt::fmt ara_warnings)

add_executable(ara main.cpp config_verb.cpp world_verb.cpp render_verb.cpp perceive_verb.cpp perception_viz.cpp ik_verb.cpp localize_verb.cpp control_verb.cpp plot.cpp plan_jump_verb.cpp jump_viz.cpp bench_verb.cpp sim_verb.cpp)
target_link_libraries(ara PRIVATE ara_program ara_cli ara::core ara::world ara::bench ara::perception ara::kinematics ara::localization ara::control ara::planning ara::sim CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ara_warnings opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(ara SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

add_executable(ara-inspection inspection_main.cpp inspection_verb.cpp mission_verb.cpp plot.cpp)
target_link_libraries(ara-inspection PRIVATE ara_program ara_cli ara::inspection ara_bench_inspection ara_bench_mission fmt::fmt ara_warnings opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(ara-inspection SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

set_target_properties(ara ara-inspection PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(ara ara-inspection)  # ara runs it for the inspection verbs
if(ARA_ROS_FOUND)  # ara perceive --bag, ara mission --bag (ros/: C++17 behind headers without ROS)
  target_link_libraries(ara PRIVATE ara_ros_convert)
  target_link_libraries(ara-inspection PRIVATE ara_ros_bridge)
  target_compile_definitions(ara PRIVATE ARA_WITH_ROS=1)
  target_compile_definitions(ara-inspection PRIVATE ARA_WITH_ROS=1)
endif()
