# The ROS 1 adapters (cmake/ara_ros.cmake found the packages): ara_msgs generated with gencpp, the
# C++17 bridge libraries and the nodes. ROS 1's headers do not compile as C++20, so everything that
# includes them is C++17, and sees the core only through headers that compile as both.
include(${PROJECT_SOURCE_DIR}/cmake/ara_ros.cmake)
set(ARA_ROS_FOUND ${ARA_ROS_FOUND} PARENT_SCOPE)
if(NOT ARA_ROS_FOUND)
  return()
endif()
cmake_policy(VERSION 3.22)  # catkin's configs lowered it

set(ARA_ROS_PREFIX ${PROJECT_BINARY_DIR}/ros)   # ROS_PACKAGE_PATH: ara_ros/ and ara_msgs/ (scripts/ros-env.sh)
set(ARA_MSGS_INCLUDE ${ARA_ROS_PREFIX}/include)

# ara_msgs: Decision, MagnetArray, PlanJump (C++ headers by gencpp, as catkin's genmsg would).
set(_msg_paths -Iara_msgs:${CMAKE_CURRENT_SOURCE_DIR}/ara_msgs/msg)
foreach(p std_msgs geometry_msgs trajectory_msgs)
  list(APPEND _msg_paths -I${p}:/usr/share/${p}/msg)
endforeach()
set(_generated "")
foreach(f msg/Decision.msg msg/MagnetArray.msg srv/PlanJump.srv)
  get_filename_component(name ${f} NAME_WE)
  set(out ${ARA_MSGS_INCLUDE}/ara_msgs/${name}.h)
  if(f MATCHES "\\.srv$")
    list(APPEND out ${ARA_MSGS_INCLUDE}/ara_msgs/${name}Request.h ${ARA_MSGS_INCLUDE}/ara_msgs/${name}Response.h)
  endif()
  add_custom_command(OUTPUT ${out}
    COMMAND /usr/bin/python3 ${ARA_GENCPP} ${CMAKE_CURRENT_SOURCE_DIR}/ara_msgs/${f} ${_msg_paths} -p ara_msgs -o ${ARA_MSGS_INCLUDE}/ara_msgs -e /usr/share/gencpp
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ara_msgs/${f} ${CMAKE_CURRENT_SOURCE_DIR}/ara_msgs/msg/Decision.msg ${CMAKE_CURRENT_SOURCE_DIR}/ara_msgs/msg/MagnetArray.msg
    COMMENT "gencpp ara_msgs/${name}" VERBATIM)
  list(APPEND _generated ${out})
endforeach()
add_custom_target(ara_msgs_generate DEPENDS ${_generated})

set(_ros_includes "")
set(_ros_libraries "")
foreach(p IN LISTS ARA_ROS_PACKAGES)
  list(APPEND _ros_includes ${${p}_INCLUDE_DIRS})
  list(APPEND _ros_libraries ${${p}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES _ros_includes)
add_library(ara_ros_deps INTERFACE)
target_include_directories(ara_ros_deps SYSTEM INTERFACE ${_ros_includes} ${ARA_MSGS_INCLUDE})
target_link_libraries(ara_ros_deps INTERFACE ${_ros_libraries})
add_dependencies(ara_ros_deps ara_msgs_generate)

function(ara_ros_cxx17 target)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  add_dependencies(${target} ara_msgs_generate)
endfunction()

# C++17. Conversions and reading a bag's clouds (ara_ros_convert: `ara perceive --bag`), the mission's
# topics and its recording (ara_ros_bridge: `ara mission --bag`, the mission node). bag_read.hpp and
# bag_record.hpp have no ROS in them: the C++20 programs include them.
add_library(ara_ros_convert STATIC src/convert.cpp src/bag_read.cpp)
target_include_directories(ara_ros_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ara_ros_convert PUBLIC ara_ros_deps ara::perception ara::kinematics PRIVATE PkgConfig::URDFDOM ara_warnings)
ara_ros_cxx17(ara_ros_convert)
add_library(ara_ros_bridge STATIC src/mission_topics.cpp src/bag_record.cpp)
target_link_libraries(ara_ros_bridge PUBLIC ara_ros_convert ara_bench_mission PRIVATE ara_warnings)
ara_ros_cxx17(ara_ros_bridge)

# The nodes' configuration through apps/ara's loader (C++20, no ROS header).
add_library(ara_ros_config STATIC src/node_config.cpp)
target_include_directories(ara_ros_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ara_ros_config PUBLIC ara_bench_mission ara::planning ara::world PRIVATE ara_program ara::inspection ara_warnings)

add_library(ara_ros_node STATIC src/node_common.cpp)
target_link_libraries(ara_ros_node PUBLIC ara_ros_bridge ara_ros_config PRIVATE yaml-cpp ara_warnings)
ara_ros_cxx17(ara_ros_node)

# The ROS package the launch files name (ROS_PACKAGE_PATH=${ARA_ROS_PREFIX}): package.xml, launch/,
# rviz/ and the nodes' executables in build/ros/ara_ros/.
set(ARA_ROS_PACKAGE_DIR ${ARA_ROS_PREFIX}/ara_ros)
foreach(node perception planner mission)  # targets ara_node_<name> (ara_<name> are the libraries), executables ara_<name>
  add_executable(ara_node_${node} nodes/${node}_node.cpp)
  target_link_libraries(ara_node_${node} PRIVATE ara_ros_node ara::sim ara_warnings)
  ara_ros_cxx17(ara_node_${node})
  set_target_properties(ara_node_${node} PROPERTIES OUTPUT_NAME ara_${node} RUNTIME_OUTPUT_DIRECTORY ${ARA_ROS_PACKAGE_DIR})
endforeach()
configure_file(ara_ros/package.xml ${ARA_ROS_PACKAGE_DIR}/package.xml COPYONLY)
set(ARA_SOURCE_DIR ${PROJECT_SOURCE_DIR})
foreach(f sim.launch nodes.launch)
  configure_file(launch/${f} ${ARA_ROS_PACKAGE_DIR}/launch/${f} @ONLY)
endforeach()
configure_file(rviz/ara.rviz ${ARA_ROS_PACKAGE_DIR}/rviz/ara.rviz COPYONLY)
# ara_msgs for the ROS tools (rosmsg, rosbag's readers): its package.xml and definitions.
file(COPY ara_msgs/package.xml ara_msgs/msg ara_msgs/srv DESTINATION ${ARA_ROS_PREFIX}/ara_msgs)
