add_library(ara_bench render_bench.cpp perception_eval.cpp perception_bench.cpp ik_bench.cpp)
add_library(ara::bench ALIAS ara_bench)
target_include_directories(ara_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ara_bench PUBLIC ara::world ara::perception ara::kinematics nlohmann_json::nlohmann_json PRIVATE ara_warnings fmt::fmt PkgConfig::PCL_SEG)
