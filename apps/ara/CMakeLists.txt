add_executable(ara main.cpp world_verb.cpp render_verb.cpp bench_verb.cpp)
target_link_libraries(ara PRIVATE ara::core ara::world ara::bench CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ara_warnings)
set_target_properties(ara PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
