# The localization section of ara's configuration: written by `ara config print localization --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
localization:  # ArUco markers
  border_margin_px: 4                     # [px] a marker with a corner closer than this to the border is cut off: not used
  min_side_px: 16                         # [px] smaller markers are too coarse to trust
  max_reprojection_px: 1.5                # [px] per marker, after PnP
  prior_tolerance_deg: 25                 # [deg] the chosen pose's normal must be within this of the expected one
  max_base_height: 0.03                   # [m] the base lies on the marker's surface; farther off, the pose is wrong
  min_marker_distance_rate: 0.01          # OpenCV's minMarkerDistanceRate: candidates whose corners are closer than this times the perimeter are one; OpenCV's 0.05 merges a printed marker's black square with its white margin's outline when the margin is under about 1/20 of the side (5 mm of 80), keeps the margin's and finds no marker
  corner_window_px: 3                     # [px] OpenCV's cornerRefinementWinSize, the half-size of the sub-pixel corner refinement's window (OpenCV's default is 5)
  duplicate_corner_px: 2                  # [px] the same id detected twice with every corner within this is one detection (found at two threshold windows); overlapping outlines farther apart are judged by their poses, outlines apart are both rejected
  on_marker_surface: true                 # the base is put on the marker's surface (its z the surface's normal, its origin on the plane): only x, y and the heading come from the image
