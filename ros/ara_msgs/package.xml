<?xml version="1.0"?>
<package format="2">
  <name>ara_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the ara_control ROS adapters (generated with gencpp by ros/CMakeLists.txt).</description>
  <maintainer email="dev@ara-control.invalid">ara_control developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
</package>
