# The control section of ara's configuration: written by `ara config print control --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
control:  # magnet arrays, wheels, tracking, coverage (Sec. III-B, III-C)
  magnet:  # magnet-array distance control (the microcontroller's)
    period_s: 0.001                       # [s] update() is called at this rate
    untouched_gap_m: 0.001                # [m] the untouched-mode gap
    pwm_limit: 255                        # [PWM counts] limit of each side's command
    side_pid:  # One per side on its own gap: kp PWM/mm, ki PWM/(mm s). (The public firmware: 40, 10, 0, one sensor.)
      kp: 300                             # output per unit error
      ki: 600                             # output per unit error and second
      kd: 0                               # output per unit error rate (on the measurement)
      output_min: -255
      output_max: 255
      derivative_tau: 0                   # [s] time constant of the derivative's first-order low-pass (0: none)
      setpoint_weight: 1                  # b in P = kp (b r - y): below 1 softens set-point steps
    level_pid:  # Levelling, on g_left - g_right (mm, set point 0): its output is added left and subtracted right. Stiffer than the per-side loops: the tilt must stay within 0.1 mm, the heave rides on the feedforward.
      kp: 1500                            # output per unit error
      ki: 3000                            # output per unit error and second
      kd: 0                               # output per unit error rate (on the measurement)
      output_min: -150
      output_max: 150
      derivative_tau: 0                   # [s] time constant of the derivative's first-order low-pass (0: none)
      setpoint_weight: 1                  # b in P = kp (b r - y): below 1 softens set-point steps
    rate_feedforward: 18                  # [PWM s/mm] PWM per mm/s of set-point ramp, added to both sides (no-load: 20)
    lift_rate_m_per_s: 0.006              # [m/s] set-point ramp away from the steel
    lower_rate_m_per_s: 0.008             # [m/s] set-point ramp towards the steel
    filter_alpha: 0.3                     # weight of a new reading in the gap filter (1: none)
    settle_band_m: 5e-05                  # [m] untouched once both filtered gaps are this close to the set point
    settle_samples: 20                    # samples in the band before reporting untouched
    contact_zone_m: 5e-05                 # [m] a side whose filtered gap is below this presses into contact
    contact_tolerance_m: 3e-05            # [m] both filtered gaps below this ...
    contact_confirm_samples: 10           # ... for this many samples, while pressing: touched
    press_pwm: 80                         # [PWM counts] downward drive of a side in the contact zone
    hold_pwm: 20                          # [PWM counts] downward command holding contact
    valid_min_m: -0.0002                  # [m] readings below this (or NaN) are out of range
    valid_max_m: 0.01                     # [m] readings above this are out of range
    out_of_range_samples: 3               # consecutive invalid readings: sensor_out_of_range
    stuck_samples: 20                     # identical readings in a row: sensor_stuck (the noise makes a live sensor change)
    disagree_tolerance_m: 0.0003          # [m] |left - right| beyond this ...
    disagree_samples: 3                   # ... this many samples in a row: sensor_disagree (descending, pressing, touched: the motors held meanwhile)
    disagree_hover_samples: 250           # ... or, hovering (the untouched gap, or lifting or lowering to it), this many while the levelling acts: the foot rocks on its wheels as it turns, and a disagreement the levelling removes is that, not a fault
    stall_pwm: 180                        # [PWM counts] a command at least this large ...
    stall_samples: 20                     # ... for this many samples (<= 100) ...
    stall_motion_m: 6e-05                 # [m] ... that moved the gap (mean of 8 readings) less than this: motor_stalled
  drive:  # the wheels' drive and odometry (wheel sizes: robot.yaml)
    motor_tau: 0.04                       # [s] first-order lag from commanded to actual wheel speed
    slip_mean: 0.003                      # fraction of the wheel's travel lost to slip (each wheel, on steel with magnets)
    slip_sigma: 0.003                     # its per-step variation
    gyro_noise: 0.002                     # [rad/s] white, per sample
    gyro_bias: 0.003                      # [rad/s] constant (unknown to the estimator)
  tracking:  # trajectory tracking (Eq. 5-6, the mixed PID, Kanayama)
    speed: 0.05                           # [m/s] v_r
    rate_hz: 100                          # [Hz] control rate
    lookahead: 0.03                       # [m] mixed PID: the heading loop aims at the path point this far ahead
    distance_pid:  # mixed PID loop 1: along-track error (m) -> m/s
      kp: 1.5                             # output per unit error
      ki: 0.2                             # output per unit error and second
      kd: 0                               # output per unit error rate (on the measurement)
      output_min: -0.1
      output_max: 0.1
      derivative_tau: 0                   # [s] time constant of the derivative's first-order low-pass (0: none)
      setpoint_weight: 1                  # b in P = kp (b r - y): below 1 softens set-point steps
    heading_pid:  # loop 2: heading error (rad) -> rad/s
      kp: 6                               # output per unit error
      ki: 0.5                             # output per unit error and second
      kd: 0.3                             # output per unit error rate (on the measurement)
      output_min: -2
      output_max: 2
      derivative_tau: 0.05                # [s] time constant of the derivative's first-order low-pass (0: none)
      setpoint_weight: 1                  # b in P = kp (b r - y): below 1 softens set-point steps
    k_x: 2                                # [1/s] Kanayama
    k_y: 1600                             # [1/m^2] (omega_n = v_r sqrt(k_y) = 2 rad/s)
    k_theta: 80                           # [1/m] damping 1
    timeout_s: 120                        # [s]
  coverage:  # coverage lanes
    camera_footprint: 0.12                # [m] width of the strip the camera images across a lane
    overlap: 0.2                          # fraction of the footprint shared by neighbouring lanes, [0, 1)
    margin: 0.17                          # [m] from the path to every edge and hole, so that both feet stay on steel (half the foot's 0.24 m width plus a 5 cm safety margin)
    angle: 0                              # [rad] lane direction in the region's frame
    step: 0.005                           # [m] spacing of the points along a lane
    min_lane: 0.02                        # [m] shorter pieces are dropped
