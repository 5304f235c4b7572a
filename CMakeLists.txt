cmake_minimum_required(VERSION 3.22)
project(ara_control VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Libraries without a type (bench/, apps/) are static. Declared here because catkin's CMake configs
# (ros/) add BUILD_SHARED_LIBS=ON to the cache when no one has.
set(BUILD_SHARED_LIBS OFF CACHE BOOL "Build the libraries without an explicit type as shared libraries")
option(ARA_WERROR "Treat warnings as errors (on in CI)" OFF)
option(ARA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ARA_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
if(ARA_SANITIZE)
  # Any report aborts the program (-fno-sanitize-recover): a test cannot pass over one. Eigen drops
  # its glibc-malloc-is-aligned assumption under ASan, so our code would free PCL's clouds (allocated
  # by Debian's uninstrumented PCL with plain malloc) with its handmade aligned free; keeping the
  # assumption keeps one allocator ABI (Eigen asserts each malloc'd block is aligned).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
option(ARA_FUZZ "Build the libFuzzer targets of fuzz/ (clang; scripts/fuzz.sh)" OFF)
if(ARA_FUZZ)
  # Every library gets libFuzzer's coverage and the sanitizers; fuzz/ links the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to our targets only; third-party headers are included as SYSTEM.
add_library(ara_warnings INTERFACE)
target_compile_options(ara_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${ARA_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# PCL through pkg-config: Debian's PCLConfig.cmake drags in VTK (and its MPI targets), which we never use.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io>=1.13)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(PCL_SEG REQUIRED IMPORTED_TARGET pcl_segmentation>=1.13 pcl_filters>=1.13 pcl_sample_consensus>=1.13)
find_package(embree 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio aruco calib3d)
find_package(fcl 0.7 REQUIRED)
find_package(ompl 1.5 REQUIRED)
find_package(Threads REQUIRED)
find_package(Torch 1.13 REQUIRED)  # libtorch-dev (CPU): the inspection CNN

include(cmake/ara_module.cmake)

add_subdirectory(src/core)
add_subdirectory(src/world)
add_subdirectory(src/perception)
add_subdirectory(src/kinematics)
add_subdirectory(src/localization)
add_subdirectory(src/control)
add_subdirectory(src/planning)
add_subdirectory(src/inspection)
add_subdirectory(firmware)
add_subdirectory(src/hal)
add_subdirectory(src/sim)
add_subdirectory(src/mission)
add_subdirectory(bench)
add_subdirectory(ros)       # the ROS 1 adapters, when ROS is installed: sets ARA_ROS_FOUND (cmake/ara_ros.cmake)
add_subdirectory(apps/ara)
include(cmake/ara_install.cmake)  # the data layout, install rules, the exported package ara::

if(ARA_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ARA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
