# Facts about the robot that the paper leaves out and that are ours to choose.
robot:
  # T_base_camera of the RGB-D camera's optical frame (z forward, x right, y down). base: origin on the
  # sole of the standing foot, z along the surface normal, x forward. Our choice: 0.55 m above the sole,
  # 0.10 m ahead of the base, pitched 45 deg down. With the real robot's pass-through range of
  # 0.5-0.72 m this sees level steel from 0.26 to 0.57 m ahead of the base (a 0.31 m deep band, room
  # for the 0.28 x 0.24 m footprint), and a wall 0.45-0.50 m ahead of the camera over its first 0.3 m.
  camera_mount: {eye: [0.10, 0.0, 0.55], target: [0.8071068, 0.0, -0.1571068]}   # target = eye + (cos 45, 0, -sin 45)
  foot_footprint: [0.28, 0.24]   # m, length x width that steel must support for a landing
  foot_body: [0.19, 0.21, 0.112] # m, the foot's body box (the lab's description)
  # Our choices below (the paper and the lab's description give none); the simulation reads them all.
  wheels:
    radius: 0.025         # m
    track: 0.23           # m, between a foot's left and right wheels
    max_speed: 0.15       # m/s at the rim
    encoder_ticks: 4096   # per wheel revolution
    stall_torque: 2.0     # N m at the wheel, the geared motor's limit
    friction: 0.7         # polyurethane tread on steel
  magnets:
    length: 0.16          # m, the array's face along the foot's x
    width: 0.16           # m
    force_contact_n: 200  # N, one half of the array at 0 gap: F(g) = F0 / (1 + g / g0)^2
    gap_scale_m: 0.001    # m, g0: 50 N per half at the untouched gap of 1 mm
    released_gap_m: 0.006 # m, a released array: F0 / 49 = 4 N per half
    friction: 0.45        # the array's face on steel (dry steel on steel)
  masses: {foot_kg: 1.8, link_kg: 0.25, camera_kg: 0.15}   # total 5.25 kg
