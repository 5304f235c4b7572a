# The mission section of ara's configuration: written by `ara config print mission --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
mission:  # the autonomous mission (Fig. 1)
  executive:  # the mission's executive
    control_rate_hz: 50                   # [Hz] wheel and odometry loop
    frame_every_m: 0.04                   # [m] of travel between camera frames while driving
    reach_m: 0.36                         # [m] the nominal stance before a jump: the best landing this far ahead of foot A (the paper's jump: 0.35); the stance search goes back from there until enough landings are within reach
    edge_clearance_m: 0.02                # [m] a lane ends this far before the drawn face's edge (plus the foot)
    settle_s: 1                           # [s] at the start, for the magnets to reach their modes
    magnet_timeout_s: 3                   # [s] for an array to report the commanded mode
    start_sigma_xy: 0.0001                # [m] how well the odometry takes the start given to it to be known (each axis); the start is given to 5 mm and 0.5 deg, but with those the batch lost completed runs (docs/mission.md, Limits)
    start_sigma_phi: 0.0001               # [rad] its heading
    seat_sigma_m: 0.002                   # [m] a jump's landing, from the seated joint angles, adds this to the position's uncertainty (each axis)
    marker_sigma_xy: 0.004                # [m] a marker fix's standard deviation
    marker_sigma_phi: 0.01                # [rad]
    edge_fixes: true                      # every frame, the edges of the face the robot stands on, as the camera sees them, matched to the drawing's (localization/edge_matcher.hpp) and fused into the odometry along what they fix
    edge_fix_max_tilt_deg: 8              # [deg] a standing face whose drawn plane is tilted more than this from the plane the robot stands on is not matched
    plane_fixes: true                     # every frame, the planes of the members the robot does not stand on (a wall ahead), as measured, against their drawn planes: the normal's direction about the standing plane's fixes the heading, the distance the position along it
    plane_fix_min_steepness_deg: 45       # [deg] a plane fixes only if its normal is at least this far from the standing plane's (a plane parallel to it fixes neither)
    plane_fix_min_area_m2: 0.05           # [m^2] and only if at least this much of it is in view
    plane_fix_max_incidence_deg: 60       # [deg] and only if the camera sees it within this angle of its normal
    plane_fix_sigma_m: 0.01               # [m] a plane fix's standard deviation along its normal (each frame; the drawing's as-built error is up to 5 mm)
    plane_fix_sigma_rad: 0.02             # [rad] its heading's
    edges:  # the standing plane's edges in the depth frame (perception/plane_edges.hpp)
      stride: 2                           # [px] every stride-th pixel of every stride-th row is classified
      run: 3                              # samples on the plane, then this many off it, along a row or column, make an edge
      on_tolerance_m: 0.012               # [m] a return this close to the plane is on it
      behind_m: 0.02                      # [m] a return this much deeper than the plane's point passed it (off the steel)
    edge_match:  # their match to the drawn face's edges
      gate_m: 0.04                        # [m] a seen point farther than this from every drawn edge (as the estimate puts it) is not one of them
      max_angle_deg: 45                   # [deg] between the direction in which the steel was seen to end and a drawn edge's outward normal, for the two to pair
      huber_m: 0.004                      # [m] residuals beyond this weigh less (Huber)
      point_sigma_m: 0.004                # [m] one seen point's standard deviation across its edge
      independent_points: 40              # the points of one frame count as at most this many independent ones (neighbours share their errors)
      iterations: 10                      # Gauss-Newton steps, each pairing the points again
      min_points: 30                      # paired points below which a frame says nothing
      heading_length_m: 0.5               # [m] a heading error counts as its arc at this distance when the fixed directions are chosen
      min_sigma_m: 0.005                  # [m] no direction is known better than this (the drawing's own accuracy; the heading: this over heading_length_m)
      max_sigma_m: 0.02                   # [m] a direction known worse than this is left to the odometry
      max_correction_m: 0.04              # [m] a match that moves the estimate farther is refused (a wrong pairing)
      max_correction_rad: 0.05            # [rad]
      max_rms_m: 0.004                    # [m] a match whose paired points lie farther from their edges (rms) is refused: some of them are not the drawn edges (a stain without returns, another member's edge)
    member_tolerance_m: 0.03              # [m] how far off a drawn face a perceived point may be and still be on it
    fresh_plane_sigmas: 3                 # the fresh frame before a jump: the target's plane may lie off its drawn one by member_tolerance_m and this many sigmas of the estimate along its normal (a survey turn's drift), its normal within fresh_plane_max_tilt_deg of the drawn one
    fresh_plane_max_tilt_deg: 10          # [deg] how far the target plane's normal in that fresh frame may be off the drawn one
    map_cell_m: 0.01                      # [m] defect-map cell
    fix_blend_s: 2                        # [s] while driving, the tracker takes a fix's step in the estimate over this time constant (0: at once)
    weigh_map_votes: true                 # each frame's votes in the defect map weigh by the estimate's uncertainty (inspection::PoseUncertainty); off: every vote alike
    map_on_measured_planes: true          # each frame's defect mask is laid on a member through the camera pose moved so that the plane the frame measured on that member lies on its drawn face (its tilt and distance from the depth, not from the estimate); off: through the estimate alone
    map_plane_max_tilt_deg: 3             # [deg] a measured plane tilted more than this from the member's drawn face leaves that frame's pose as the estimate has it
    plane_tolerance_m: 0.012              # [m] a depth point this close to a perceived plane is on it (for the map)
    candidate_step_m: 0.05                # [m] grid of landings over a perceived plane's drawn face
    drawn_margin_m: 0.02                  # [m] a landing or follower placement only the drawing vouches for stays this far inside its face
    touch_tolerance_m: 0.0003             # [m] the guarded touch-down stops with the sole this close to the steel
    level_tolerance_m: 0.00015            # [m] |left - right| the guarded touch-down leaves (the array faults beyond 0.3 mm)
    standoff_m: 0.0002                    # [m] the guarded move aims the sole this far above the steel (the arm must not press it in)
    guard_settle_s: 0.3                   # [s] the arm settles this long before the sensors are read
    guard_max_m: 0.02                     # [m] how far it may move the swing foot in all
    approach_stop_m: 0.0025               # [m] the swing foot's approach stops where either sensor reads its sole this close to the steel (the steel nearer than planned: the arm would press into it and pry the standing foot up)
    guard_creep_m: 0.002                  # [m] steps along its normal while neither sensor sees steel (farther than planned; the sensors see 4 mm beyond the released gap)
    relax_torque_nm: 3                    # [N m] every joint while both feet are touched, for relax_s: the closed chain
    relax_s: 0.3                          # [s] lets go of its servos' strain before the standing foot is released
    seat_torque_nm: 1                     # [N m] the swing foot's pitch joint (j6 next to foot B, j1 next to foot A) while its array engages: below the magnets' pull, so the sole seats flat on the steel (the two sensors measure roll, nothing measures pitch)
    survey: true                          # a full turn in place before each jump and on a level last member where the views left the face seen less than views.target_seen: the camera, looking ahead, sees the face all round
    views:  # where to look next on a level face (mission/views.hpp)
      enabled: true                       # on a level face, before its lane, moves that show the camera what the lane will not (under and behind the start, the sides); on since 2026-12-22: over seeds 1-200 the map's IoU 0.663 -> 0.683, completed 184 -> 183 (docs/mission.md)
      target_seen: 0.97                   # no more moves once the map has seen this fraction of the face
      sample_m: 0.02                      # [m] the face's unseen map cells are sampled on this grid for the prediction
      turn_step_deg: 30                   # [deg] candidate turns are the multiples of this, either way, up to 180
      min_gain: 0.05                      # a move must be predicted to show at least this fraction of the face (at 1 %, turns of 120-330 deg for 1 % more drifted the estimate: two_slabs seeds 8 and 13)
      max_moves: 12                       # moves at most per face
      image_margin: 0.05                  # of the image's width and height on each side: a sample predicted this near the image's edge does not count as seen
      move_overhead_s: 2                  # [s] the time a move costs beyond its motion (settling, the frame at its end)
      budget_s: 300                       # [s] of robot time for one face's moves, the way back included
      home_within_m: 0.3                  # [m] the moves begin and end at the nearest place this far along the lane at most where the robot can turn round and a marker is in view (the marker's fix takes out what the turns' skid moved)
      return_within_m: 0.05               # [m] the way back drives to where the views began only from farther than this; nearer, it only turns to the heading there (the turns' skid moves the feet by centimetres, and a turn to face a point 2 cm away may leave no room to drive or to turn back)
      max_turn_deg: 360                   # [deg] the moves and the way back turn this much at most in all: each half turn's skid moves the feet by 2-4 cm that nothing measures (one look back and the turn home: 360)
      turn_rate: 0.12                     # [rad/s] a turn in place's mean rate as the robot turns it, for a move's time (the skid: the wheels' commanded 0.6 turn 180 deg in 20-36 s on two_slabs)
    still_updates: false                  # at every stop, once no wheel has moved a tick for 0.2 s, zero-velocity updates of the odometry (the gyro learns its bias: Odometry::still); off by default until measured against the batch (docs/mission.md)
    turn_clearance_m: 0.01                # [m] of the feet's bodies from the drawn face's edges during a turn
    turn_rate: 0.6                        # [rad/s] the wheel speeds' commanded turn rate (the skid turns slower)
    turn_gain: 2                          # [1/s] on the heading error (gyro-fused odometry)
    inspect_range_m: 0.8                  # [m] pixels farther from the camera are not mapped (too few pixels per cell)
    turn_accel: 0.5                       # [rad/s^2] the commanded turn rate's ramp
    turn_tolerance_rad: 0.02              # the heading is reached
    turn_frame_rad: 0.35                  # a frame every this much turn
    turn_timeout_s: 60                    # [s] per half turn, and no less for a smaller one (the skid turns 360 deg in 53-60 s on the generated floors: a full turn gets twice this)
    turn_position_sigma_m: 0.01           # [m] of foot A's position set from a turn's geometry
    turn_pivot_offset_m: 0.01             # [m] the skid turns about a point this far from the feet's midpoint, on the inside of the turn (measured on the simulated robot: 8-11 mm, both ways round, docs/mission.md); a real robot's is measured the same way
    turn_min_rate: 0.105                  # [rad/s] a turn in place that turns slower than this (the gyro's rate, turn_rate_settle_s after the commanded rate is up, over turn_rate_window_s) goes the other way round instead, once: the skid's slowest steady rate (about 5 deg/s against 7 and 10.6) is the one whose pivot walks 8-9 cm off the feet's midpoint (docs/mission.md); 0: off
    turn_rate_settle_s: 1                 # [s] the commanded rate is up this long before the turn's rate is measured
    turn_rate_window_s: 2                 # [s] the turn's rate is measured over this long
    max_candidates: 40                    # landings handed to the landing choice: those within the arm's reach first, each group best first
    reach_ik_attempts: 20                 # IK restarts of the reach check (landing and stand-off within the joint limits) that orders the landings and chooses the stance
    stance_step_m: 0.02                   # [m] where foot A stops before a jump: searched in these steps along the lane that is left
    min_reachable: 6                      # the stance nearest to reach_m from the best landing that has at least this many landings within reach
    mount_calibration_frames: 10          # the camera mount's roll, pitch and height are corrected on the surface the sole stands on, a running mean over this many frames; 0: off
    max_jumps: 8                          # jumps at most in one mission
    max_sim_time_s: 900                   # [s] of robot time: the outer safety net (status aborted)
  drawing:  # the structure's drawing
    link_gap_m: 0.12                      # [m] faces closer than this are linked
