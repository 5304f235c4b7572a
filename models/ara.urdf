<?xml version="1.0"?>
<!-- The ARA robot for ara_control, from the facts in shared DESIGN.md (the lab's public robot
     description): foot A (base_link, origin on its sole, z out of the sole), six revolute joints
     j1..j6, foot B. end_effector is the lab's tip frame (z along the chain, into foot B's sole);
     foot_b is ours: the same point with z out of the sole, like base_link, so that a landing pose is
     "z = the surface's outward normal" for either foot. Collision boxes: the feet 0.19 x 0.21 x
     0.112 m (the lab's body box), the links 0.07 m square around the chain. Our choices, stated:
     wheel frames at the feet's sides, magnet-array frames 1 mm above each sole, and the RGB-D
     camera on a mast on foot A (config/robot.yaml's mount: 0.10 m ahead, 0.55 m up, 45 deg down).
     Joint efforts (30 N m) are ours too: the simulated jump of the paper peaks at about 20 N m
     (the jump scenario of ara sim, its peak_joint_torque_nm), and 10 N m could not lift foot B. -->
<robot name="ara">
  <link name="base_link">
    <collision><origin xyz="0 0 0.056" rpy="0 0 0"/><geometry><box size="0.19 0.21 0.112"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.163" rpy="0 0.4084 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4584" upper="0.6416" effort="30" velocity="0.5"/>
  </joint>
  <link name="link1">
    <collision><origin xyz="0 0 0.0445" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.089"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.089" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="0.5"/>
  </joint>
  <link name="link2">
    <collision><origin xyz="0 0 0.0425" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.085"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.085" rpy="0 -0.314593 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1858407346" upper="0.2641592654" effort="30" velocity="0.5"/>
  </joint>
  <link name="link3">
    <collision><origin xyz="0 0 0.07606" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.15212"/></geometry></collision>
  </link>
  <joint name="j4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.15212" rpy="0 -0.879646 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.620354" upper="0.849646" effort="30" velocity="0.5"/>
  </joint>
  <link name="link4">
    <collision><origin xyz="0 0 0.0425" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.085"/></geometry></collision>
  </link>
  <joint name="j5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.085" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="0.5"/>
  </joint>
  <link name="link5">
    <collision><origin xyz="0 0 0.0445" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.089"/></geometry></collision>
  </link>
  <joint name="j6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0.089" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.05" upper="1.05" effort="30" velocity="0.5"/>
  </joint>
  <link name="link6">
    <collision><origin xyz="0 0 0.0255" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.051"/></geometry></collision>
  </link>
  <joint name="j_end" type="fixed"><parent link="link6"/><child link="end_effector"/><origin xyz="0 0 0.163" rpy="0 0 0"/></joint>
  <link name="end_effector">
    <collision><origin xyz="0 0 -0.056" rpy="0 0 0"/><geometry><box size="0.19 0.21 0.112"/></geometry></collision>
  </link>
  <joint name="j_foot_b" type="fixed"><parent link="end_effector"/><child link="foot_b"/><origin xyz="0 0 0" rpy="3.141592653589793 0 0"/></joint>
  <link name="foot_b"/>
  <joint name="j_wheel_a_left" type="fixed"><parent link="base_link"/><child link="wheel_a_left"/><origin xyz="0 0.115 0.03" rpy="0 0 0"/></joint>
  <link name="wheel_a_left"/>
  <joint name="j_wheel_a_right" type="fixed"><parent link="base_link"/><child link="wheel_a_right"/><origin xyz="0 -0.115 0.03" rpy="0 0 0"/></joint>
  <link name="wheel_a_right"/>
  <joint name="j_magnet_a" type="fixed"><parent link="base_link"/><child link="magnet_a"/><origin xyz="0 0 0.001" rpy="0 0 0"/></joint>
  <link name="magnet_a"/>
  <joint name="j_wheel_b_left" type="fixed"><parent link="foot_b"/><child link="wheel_b_left"/><origin xyz="0 0.115 0.03" rpy="0 0 0"/></joint>
  <link name="wheel_b_left"/>
  <joint name="j_wheel_b_right" type="fixed"><parent link="foot_b"/><child link="wheel_b_right"/><origin xyz="0 -0.115 0.03" rpy="0 0 0"/></joint>
  <link name="wheel_b_right"/>
  <joint name="j_magnet_b" type="fixed"><parent link="foot_b"/><child link="magnet_b"/><origin xyz="0 0 0.001" rpy="0 0 0"/></joint>
  <link name="magnet_b"/>
  <!-- camera_optical: z forward, x right, y down; T_base_camera = config/robot.yaml camera_mount. -->
  <joint name="j_camera" type="fixed"><parent link="base_link"/><child link="camera_optical"/>
    <origin xyz="0.1 0 0.55" rpy="-2.356194490192345 0 -1.5707963267948966"/></joint>
  <link name="camera_optical"/>
</robot>
