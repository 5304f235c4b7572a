ara_test(core SOURCES core/test_polygon.cpp core/test_pose.cpp core/test_config.cpp core/test_params.cpp core/test_cloud_io.cpp core/test_region_raster.cpp
  core/test_data_dir.cpp)
ara_test(world SOURCES world/test_world_file.cpp world/test_builders.cpp world/test_corrosion.cpp world/test_camera.cpp
  DEPS opencv_aruco opencv_imgproc opencv_core)
target_include_directories(test_world SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The layering rules a compiler does not check (MuJoCo only in src/sim; nothing below the hal includes hal or sim).
add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli.sh $<TARGET_FILE:ara> ${PROJECT_SOURCE_DIR})
# cmake --install into a temporary prefix: the installed ara from / with its default data, and a user
# project built against find_package(ara).
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(install PROPERTIES PROCESSORS 2)
ara_test(perception SOURCES perception/test_paper_area.cpp perception/test_pipeline.cpp perception/test_scenes.cpp
  perception/test_real_frames.cpp
  DEPS ara::bench ara::world)
ara_test(kinematics SOURCES kinematics/test_kinematics.cpp)
ara_test(localization SOURCES localization/test_localization.cpp localization/test_edge_matcher.cpp localization/test_real_photos.cpp DEPS ara::bench ara::control ara::perception ara::world opencv_aruco opencv_calib3d opencv_imgproc opencv_core fmt::fmt)
target_include_directories(test_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
ara_test(control SOURCES control/test_pid.cpp control/test_mobile.cpp control/test_magnet.cpp DEPS ara::sim)
ara_test(planning SOURCES planning/test_jump_sequence.cpp planning/test_collision.cpp planning/test_jump_planner.cpp planning/test_landing.cpp planning/test_jump_executor.cpp DEPS ara::world ara::bench ara::sim)
ara_test(inspection SOURCES inspection/test_inspection.cpp inspection/test_appearance.cpp DEPS ara_bench_inspection)
ara_test(sim SOURCES sim/test_sim.cpp DEPS ara::world)
# The searches give the same answers beside two busy processes as on a quiet machine (alone: it
# makes its own load).
add_test(NAME determinism_under_load
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_determinism.sh $<TARGET_FILE:ara> $<TARGET_FILE:test_planning> ${PROJECT_SOURCE_DIR})
set_tests_properties(determinism_under_load PROPERTIES RUN_SERIAL TRUE)
ara_test(mission SOURCES mission/test_mission.cpp mission/test_views.cpp DEPS ara_bench_mission ara::inspection ara::world ara::sim)
# The firmware's core on the host (the same sources as the AVR image).
add_executable(test_firmware firmware/test_protocol.cpp firmware/test_firmware.cpp firmware/test_serial_port.cpp)
target_link_libraries(test_firmware PRIVATE ara::firmware_core ara::hal_serial ara::sim ara_warnings GTest::gtest GTest::gtest_main util)
target_compile_definitions(test_firmware PRIVATE ARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_firmware DISCOVERY_TIMEOUT 60)
# The AVR image itself in simavr, the host driver on its UART, the simulated arrays and wheels on its pins.
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
add_executable(test_firmware_sil firmware/test_sil.cpp firmware/simavr_board.cpp)
target_link_libraries(test_firmware_sil PRIVATE ara::hal_serial ara::sim PkgConfig::SIMAVR simavrparts ara_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(test_firmware_sil PRIVATE ARA_FIRMWARE_ELF="${ARA_FW_ELF}")
target_include_directories(test_firmware_sil SYSTEM PRIVATE /usr/include/simavr/parts)
add_dependencies(test_firmware_sil ara_firmware_avr)
gtest_discover_tests(test_firmware_sil DISCOVERY_TIMEOUT 60)
add_test(NAME firmware_size COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/test_size.sh ${ARA_FW_ELF})

# The headers the ROS adapters include compile as C++17 with every warning (ROS 1's message headers
# do not compile as C++20): checked whether or not ROS is installed.
add_library(test_cxx17_headers OBJECT cxx17/headers.cpp)
target_link_libraries(test_cxx17_headers PRIVATE ara_bench_mission ara::planning ara::sim ara::world ara_warnings)
set_target_properties(test_cxx17_headers PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(test_cxx17_headers PRIVATE -Werror)

if(ARA_ROS_FOUND)
  # The adapters without a master (conversions, markers, bags), then against a real roscore.
  add_executable(test_ros_bridge ros/test_ros_bridge.cpp)
  target_link_libraries(test_ros_bridge PRIVATE ara_ros_bridge ara::world yaml-cpp ara_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_ros_bridge PRIVATE ARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(test_ros_bridge PROPERTIES CXX_STANDARD 17)
  gtest_discover_tests(test_ros_bridge DISCOVERY_TIMEOUT 60)
  add_executable(test_ros_live ros/test_ros_live.cpp)
  target_link_libraries(test_ros_live PRIVATE ara_ros_convert ara::world nlohmann_json::nlohmann_json ara_warnings GTest::gtest)
  set_target_properties(test_ros_live PROPERTIES CXX_STANDARD 17)
  add_test(NAME ros_live COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/test_ros_live.sh ${PROJECT_BINARY_DIR} $<TARGET_FILE:test_ros_live>)
  add_dependencies(test_ros_live ara_node_perception ara_node_planner ara_node_mission)
  set_tests_properties(ros_live PROPERTIES TIMEOUT 600)
  # ara mission --bag records a short mission; ara perceive --bag decides on its clouds.
  add_test(NAME ros_bag_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/test_bag_cli.sh $<TARGET_FILE:ara> ${PROJECT_SOURCE_DIR})
endif()
