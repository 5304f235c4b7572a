# Facts about the robot that the paper leaves out and that are ours to choose.
robot:
  # T_base_camera of the RGB-D camera's optical frame (z forward, x right, y down). base: origin on the
  # sole of the standing foot, z along the surface normal, x forward. Our choice: 0.55 m above the sole,
  # 0.10 m ahead of the base, pitched 45 deg down. With the real robot's pass-through range of
  # 0.5-0.72 m this sees level steel from 0.26 to 0.57 m ahead of the base (a 0.31 m deep band, room
  # for the 0.28 x 0.24 m footprint), and a wall 0.45-0.50 m ahead of the camera over its first 0.3 m.
  camera_mount: {eye: [0.10, 0.0, 0.55], target: [0.8071068, 0.0, -0.1571068]}   # target = eye + (cos 45, 0, -sin 45)
  foot_footprint: [0.28, 0.24]   # m, length x width that steel must support for a landing
