<!-- The simulated ARA robot on a steel world with the mission's executive, perception, the jump
     planner, robot_state_publisher and RViz. roslaunch ara_ros sim.launch [rviz:=false] [world:=...]
     (scripts/ros.sh sets ROS_PACKAGE_PATH). ara's parameters: config/*.yaml under /ara. -->
<launch>
  <!-- the nodes find models/, config/ and worlds/ here (the build tree's links to the sources) -->
  <env name="ARA_DATA_DIR" value="$(optenv ARA_DATA_DIR @PROJECT_BINARY_DIR@/share/ara)"/>
  <arg name="world" default="worlds/two_slabs.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="realtime" default="1.0"/>       <!-- x wall time; 0: as fast as it runs -->
  <arg name="max_time" default="0"/>         <!-- s of robot time; 0: mission.executive.max_sim_time_s -->
  <arg name="bag" default=""/>               <!-- record every topic of the mission here -->
  <arg name="rviz" default="true"/>
  <arg name="exit_when_done" default="false"/>
  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="@ARA_SOURCE_DIR@/models/ara.urdf"/>
  <group ns="ara">
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/perception.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/control.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/kinematics.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/planning.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/localization.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/mission.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/sim.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/camera.yaml"/>
  </group>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node pkg="ara_ros" type="ara_perception" name="ara_perception" output="screen"/>
  <node pkg="ara_ros" type="ara_planner" name="ara_planner" output="screen">
    <param name="world" value="$(arg world)"/>
  </node>
  <node pkg="ara_ros" type="ara_mission" name="ara_mission" output="screen" required="$(arg exit_when_done)">
    <param name="world" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="max_time" value="$(arg max_time)"/>
    <param name="bag" value="$(arg bag)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find ara_ros)/rviz/ara.rviz"/>
</launch>
