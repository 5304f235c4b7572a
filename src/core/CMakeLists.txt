configure_file(${PROJECT_SOURCE_DIR}/include/ara/core/version.hpp.in ${PROJECT_BINARY_DIR}/include/ara/core/version.hpp)
ara_module(core
  SOURCES validate.cpp pose.cpp config.cpp params.cpp robot_facts.cpp log.cpp cloud_io.cpp image_io.cpp polygon.cpp region_raster.cpp aruco.cpp data_dir.cpp
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp fmt::fmt
  PRIVATE_DEPS spdlog::spdlog PkgConfig::PCL_IO opencv_core opencv_imgproc opencv_imgcodecs opencv_aruco)
target_include_directories(ara_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)  # version.hpp
target_include_directories(ara_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
