find_package(OpenMP REQUIRED)  # only to set and read its thread count in the benchmarks
add_library(ara_bench render_bench.cpp perception_eval.cpp perception_bench.cpp ik_bench.cpp localization_eval.cpp control_bench.cpp jump_bench.cpp sim_bench.cpp)
add_library(ara::bench ALIAS ara_bench)
target_include_directories(ara_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ara_bench PUBLIC ara::world ara::perception ara::kinematics ara::localization ara::control ara::planning ara::sim nlohmann_json::nlohmann_json PRIVATE ara_warnings fmt::fmt PkgConfig::PCL_SEG opencv_core opencv_imgproc OpenMP::OpenMP_CXX)
target_include_directories(ara_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The inspection CNN's data, benchmark and map evaluation: apart, so that only what uses libtorch links it.
add_library(ara_bench_inspection seg_data.cpp seg_appearance.cpp)
target_include_directories(ara_bench_inspection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ara_bench_inspection PUBLIC ara_bench ara::inspection PRIVATE ara_warnings fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(ara_bench_inspection SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The mission on the MuJoCo robot and its evaluation against the truth (ara mission).
add_library(ara_bench_mission mission_run.cpp generated.cpp)
target_include_directories(ara_bench_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ara_bench_mission PUBLIC ara_bench ara::mission ara::sim ara::world PRIVATE ara::inspection ara_warnings fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(ara_bench_mission SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
