# An I-girder segment: the robot stands on the top flange (z = 0), which ends in a flange-to-web
# transition over its side edges, and beyond the girder's end lies a splice plate 7 cm lower than the
# deck (the paper's Fig. 12). Member frames: top face z = 0, steel in z in [-thickness, 0].
shapes:
  - type: i_girder
    name: girder                                   # top_flange, web, bottom_flange
    pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}   # along x in [-0.6, 0.6]
    length: 1.2
    flange_width: 0.36
    depth: 0.45
    flange_thickness: 0.016
    web_thickness: 0.011
    corrosion: {seed: 21, coverage: 0.2}
  - type: plate
    name: lower_plate
    # 0.8 m long: the 0.58 m long robot stands on it whole, both feet clear of the bolt group.
    pose: {xyz: [1.02, 0.0, -0.07], rpy: [0, 0, 0]}   # x in [0.62, 1.42], 7 cm below the deck
    size: [0.8, 0.45]
    thickness: 0.02
    bolt_holes:
      - {centre: [0.08, 0.0], rows: 3, cols: 2, pitch: 0.08, diameter: 0.024}
    corrosion: {seed: 22, coverage: 0.35}
  - type: stiffener
    name: stiffener_left
    pose: {xyz: [-0.3, 0.0055, -0.016], rpy: [0, 0, 1.5707963267948966]}   # on the web's +y face
    height: 0.418
    width: 0.12
    thickness: 0.01
  - type: stiffener
    name: stiffener_right
    pose: {xyz: [0.3, 0.0055, -0.016], rpy: [0, 0, 1.5707963267948966]}
    height: 0.418
    width: 0.12
    thickness: 0.01
markers:
  - {id: 7, dictionary: DICT_4X4_50, member: girder/top_flange, xy: [-0.45, 0.0], size: 0.08}
views:
  # robot_*: the robot's camera (config/robot.yaml's mount) with the base on the deck at x = -0.5 and
  # at x = 0.30 (near the girder's end) facing +x.
  - {name: robot_deck, eye: [-0.40, 0.0, 0.55], target: [0.3071, 0.0, -0.1571]}
  - {name: robot_step, eye: [0.40, 0.0, 0.55], target: [1.1071, 0.0, -0.1571]}
  - {name: overview, eye: [-0.9, -1.2, 0.9], target: [0.3, 0.0, -0.15]}
