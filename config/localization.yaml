# The localization section of ara's configuration: written by `ara config print localization --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
localization:  # ArUco markers
  border_margin_px: 4                     # [px] a marker with a corner closer than this to the border is cut off: not used
  min_side_px: 16                         # [px] smaller markers are too coarse to trust
  max_reprojection_px: 1.5                # [px] per marker, after PnP
  prior_tolerance_deg: 25                 # [deg] the chosen pose's normal must be within this of the expected one
  max_base_height: 0.03                   # [m] the base lies on the marker's surface; farther off, the pose is wrong
