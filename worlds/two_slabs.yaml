# The paper's experiment (section IV): two corroded steel slabs perpendicular to each other.
# The robot stands on the floor slab facing +x; the wall slab rises at x = 0.8 m with its surface
# facing the robot. The floor reaches back to x = -0.4: the 0.58 m long robot must stand fully on it
# at 0.5 m before the wall, where its camera (config/robot.yaml) sees a landing on the wall whole. Member frames: top face z = 0, steel in z in [-thickness, 0].
shapes:
  - type: plate
    name: floor_slab
    pose: {xyz: [0.2, 0.0, 0.0], rpy: [0, 0, 0]}      # spans x in [-0.4, 0.8], y in [-0.3, 0.3]
    size: [1.2, 0.6]
    thickness: 0.012
    corrosion: {seed: 11, coverage: 0.25}
  - type: plate
    name: wall_slab
    # Ry(-pi/2): the surface normal is -x (towards the robot), member x points up.
    # 0.9 m wide: both feet of the 0.58 m long robot fit on it side by side, with room to spare.
    pose: {xyz: [0.8, 0.0, 0.3], rpy: [0, -1.5707963267948966, 0]}   # face at x = 0.8, z in [0, 0.6], y in [-0.45, 0.45]
    size: [0.6, 0.9]
    thickness: 0.012
    corrosion: {seed: 12, coverage: 0.3}
markers:
  - {id: 3, dictionary: DICT_4X4_50, member: floor_slab, xy: [0.25, 0.15], size: 0.08, yaw: 0.0}
views:
  # robot_*: the robot's camera (config/robot.yaml's mount) with the base (the standing foot's sole)
  # at x = 0 and x = 0.28 facing +x: camera at base + (0.10, 0, 0.55), pitched 45 deg down.
  - {name: robot_floor, eye: [0.10, 0.0, 0.55], target: [0.8071, 0.0, -0.1571]}
  - {name: robot_wall, eye: [0.38, 0.0, 0.55], target: [1.0871, 0.0, -0.1571]}
  - {name: overview, eye: [-0.6, -0.9, 1.1], target: [0.45, 0.0, 0.15]}
