add_executable(ara main.cpp world_verb.cpp render_verb.cpp perceive_verb.cpp perception_viz.cpp ik_verb.cpp localize_verb.cpp control_verb.cpp plot.cpp plan_jump_verb.cpp jump_viz.cpp bench_verb.cpp inspection_verb.cpp)
target_link_libraries(ara PRIVATE ara::core ara::world ara::bench ara::perception ara::kinematics ara::localization ara::control ara::planning ara::inspection CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ara_warnings opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(ara SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(ara PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
