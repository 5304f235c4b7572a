# The kinematics section of ara's configuration: written by `ara config print kinematics --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
kinematics:  # the arm's kinematics (Sec. III-D)
  ik:  # inverse kinematics
    tolerance: 1e-06                      # [m, rad] an attempt converges below this
    accept_tolerance: 1e-05               # [m, rad] what counts as solved
    max_iterations: 80                    # per attempt
    max_attempts: 500                     # per solve: the descent from the seed, then seeded restarts; bounds the search
    timeout_ms: 1000                      # [ms] safety net only: a solve still running after this stops with status timeout
    seed: 1                               # restart seeds (each solve starts the sequence anew)
