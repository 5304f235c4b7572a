<?xml version="1.0"?>
<package format="2">
  <name>ara_ros</name>
  <version>0.1.0</version>
  <description>ara_control's ROS 1 nodes: ara_perception, ara_planner and ara_mission (the simulated robot and the executive), their launch files and RViz configuration. Built by ara_control's CMake (ros/), no catkin workspace.</description>
  <maintainer email="dev@ara-control.invalid">ara_control developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>ara_msgs</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
</package>
