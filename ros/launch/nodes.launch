<!-- Perception and the jump planner alone, for a real robot's camera driver or a bag:
     roslaunch ara_ros nodes.launch cloud:=/camera/depth/points world:=worlds/two_slabs.yaml -->
<launch>
  <!-- the nodes find models/, config/ and worlds/ here (the build tree's links to the sources) -->
  <env name="ARA_DATA_DIR" value="$(optenv ARA_DATA_DIR @PROJECT_BINARY_DIR@/share/ara)"/>
  <arg name="world" default="worlds/two_slabs.yaml"/>
  <arg name="cloud" default="/camera/depth/points"/>
  <arg name="extrinsics" default="tf"/>   <!-- tf: base_link <- the cloud's frame; robot_yaml: config/robot.yaml's camera_mount -->
  <group ns="ara">
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/perception.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/planning.yaml"/>
    <rosparam command="load" file="@ARA_SOURCE_DIR@/config/camera.yaml"/>
  </group>
  <node pkg="ara_ros" type="ara_perception" name="ara_perception" output="screen">
    <param name="cloud_topic" value="$(arg cloud)"/>
    <param name="extrinsics" value="$(arg extrinsics)"/>
  </node>
  <node pkg="ara_ros" type="ara_planner" name="ara_planner" output="screen">
    <param name="world" value="$(arg world)"/>
  </node>
</launch>
