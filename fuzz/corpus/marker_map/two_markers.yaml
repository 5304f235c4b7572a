markers:
  - id: 7
    dictionary: DICT_5X5_100
    size: 0.1
    pose: {xyz: [0.8, -0.2, 0.3], rpy: [0, -1.5707963268, 0]}
  - {id: 0, size: 0.05, pose: {eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0]}}
