# Marker map of worlds/two_slabs.yaml: each pose is the marker frame in the world (OpenCV's: x right, y up, z out of the face).
markers:
  - {id: 3, dictionary: DICT_4X4_50, size: 0.08, pose: {xyz: [0.45, 0.15, 0], rpy: [0, 0, 0]}}
