# ROS 1 (Debian 12's roscpp, rosbag, tf2 and the standard messages; no catkin workspace), included by
# ros/CMakeLists.txt: catkin's CMake configs set BUILD_SHARED_LIBS, an older minimum version and
# compile definitions for the whole directory, so they are read in ros/'s scope only. ARA_ROS: AUTO
# builds the adapters when the packages are installed (scripts/install-deps.sh installs them),
# ON requires them, OFF builds the core alone. The sanitizer and fuzz builds leave ROS out (Debian's
# ROS libraries are not instrumented).
set(ARA_ROS AUTO CACHE STRING "ROS 1 adapters in ros/: AUTO (when installed), ON or OFF")
set_property(CACHE ARA_ROS PROPERTY STRINGS AUTO ON OFF)
set(ARA_ROS_FOUND OFF)
if(NOT ARA_ROS STREQUAL "OFF" AND NOT ARA_SANITIZE AND NOT ARA_FUZZ)
  # catkin's CMake helpers run Python: Debian's, which has the ROS modules (not a pyenv or venv one).
  set(Python3_EXECUTABLE /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
  set(ARA_ROS_PACKAGES roscpp rosbag tf2_ros std_msgs geometry_msgs sensor_msgs nav_msgs tf2_msgs trajectory_msgs visualization_msgs rosgraph_msgs)
  set(_missing "")
  foreach(p IN LISTS ARA_ROS_PACKAGES)
    find_package(${p} QUIET)
    if(NOT ${p}_FOUND)
      list(APPEND _missing ${p})
    endif()
  endforeach()
  find_file(ARA_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
  if(NOT ARA_GENCPP OR NOT EXISTS /usr/share/std_msgs/msg/Header.msg)
    list(APPEND _missing "gencpp / message definitions (python3-gencpp, ros-std-msgs)")
  endif()
  if(_missing)
    if(ARA_ROS STREQUAL "ON")
      message(FATAL_ERROR "ARA_ROS=ON but these ROS packages are missing: ${_missing} (scripts/install-deps.sh installs them)")
    endif()
    message(STATUS "ROS adapters: off (missing ${_missing})")
  else()
    set(ARA_ROS_FOUND ON)
    message(STATUS "ROS adapters: on (ros/)")
  endif()
endif()
