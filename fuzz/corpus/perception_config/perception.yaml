# Switching-control perception (paper section III-A). Units: m, deg where the key says so.
perception:
  # Pass-through on the camera's z. The real robot used [0.5, 0.72] with its camera mount; with ours
  # (config/robot.yaml) that band is only 0.31 m deep on level steel, too little to see a landing 7 cm
  # lower whole, so we use [0.45, 1.0]. Voxel leaf: the real robot's 5 mm.
  # pixel_stride 2: every other pixel of every other row of an organised cloud (1 = PCL's VoxelGrid exactly).
  preprocess: {pass_axis: 2, pass_min: 0.45, pass_max: 1.0, voxel_leaf: 0.005, pixel_stride: 2}
  planes: {distance_threshold: 0.01, max_planes: 5, min_plane_points: 150, piece_cell: 0.01, min_piece_points: 60, seed: 1}
  boundary: {slicing: 0.02}                         # Algorithm 1: alpha_s
  area: {n: 5, m: 3, t: 0.02}   # Algorithm 2 (the paper's n, m, t; the footprint is robot.yaml's foot_footprint)
  footing: {cell: 0.01, hole_close: 0.012, safety_margin: 0.01, yaw_step_deg: 15}
  base_height: 0.0               # the standing surface is the base frame's z = 0 (the sole)
  height_tolerance: 0.01         # Eq. 4's "equal", with depth noise
  attitude_tolerance_deg: 5.0
  continuation_tolerance: 0.03  # m: the standing surface reaches this close to the nearest base-plane point in view
  camera: {width: 640, height: 480, fx: 570.3, fy: 570.3, cx: 319.5, cy: 239.5}   # intrinsics of the cloud (for the view's near limit)
