# The planning section of ara's configuration: written by `ara config print planning --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
planning:  # the jump: landing choice, RRT-Connect, the sequence (Sec. III-D)
  landing:
    plan:  # for each candidate that passes the screen
      standoff: 0.02                      # [m] along the target's normal, where the approach starts
      approach_steps: 10                  # IK poses along the approach
      resolution: 0.005                   # [rad] largest joint step between checked states (dense check)
      planning_resolution: 0.02           # [rad] edge checks while planning; the result is re-checked at `resolution`
      ik_attempts: 300                    # IK attempts for the goal solutions (several distinct ones), at most
      ik_patience: 50                     # IK restarts in a row without a new goal solution before it stops early
      max_planner_iterations: 20000       # RRT-Connect's bound per solve (its termination-condition checks)
      timeout_s: 10                       # [s] safety net only: planning still running after this stops with status timeout
      max_velocity: 0.5                   # [rad/s] every joint
      max_acceleration: 1                 # [rad/s^2] every joint
      sample_period: 0.01                 # [s] of the returned trajectory
    screen_ik_attempts: 100               # IK attempts of each screening solve (landing pose, stand-off)
  max_retries: 2                          # re-plans after failures (JumpSequence)
  follower_clearance_m: 0.01              # [m] once lifted off, the follower's foot keeps this far from the surface it left (its plane moved this much towards it for the plan; the collision check itself has no margin): the arm, hanging from the landing foot, sags and lags its path, and foot A's body struck the floor in two of generated seeds 1-200 (docs/mission.md); less than follower_min_lift_m
  follower_min_lift_m: 0.012              # [m] the follower's lift straight off the surface it leaves goes the stand-off, or as far as a joint limit lets it once it is this far up (more than follower_clearance_m): next to a limit of J4 the lift stopped 14-17 mm up and the candidate was refused (generated seeds 89 and 115, docs/mission.md)
  convenient: [-0.9, 0, -0.6, 0.5, 0, 0]  # [rad] P_conv: foot B lifted behind the robot (the paper's convenient pose), joints 1-6
  mobile: {xyz: [-0.3, 0, 0], rpy: [0, 0, 3.141592653589793]}  # T_footA_footB of the mobile configuration (m, rad)
