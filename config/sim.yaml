# The sim section of ara's configuration: written by `ara config print sim --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
sim:  # the simulated robot (MuJoCo)
  physics:
    timestep_s: 0.004                     # [s] one physics step and servo update (the magnet arrays run at 1 kHz inside it)
    solver_iterations: 30                 # MuJoCo's Newton solver
    noslip_iterations: 5                  # MuJoCo's no-slip post-solver: static friction without creep
    impratio: 10                          # frictional-to-normal impedance ratio (elliptic cones): stiff friction
    contact_timeconst_s: 0.008            # [s] solref[0] of every contact (>= 2 timesteps)
    joint_armature: 0.05                  # [kg m^2] each arm joint's geared rotor reflected to the joint
    joint_kp: 3000                        # [N m/rad] the arm servos' position gain
    joint_kd: 30                          # [N m s/rad] their damping (implicit, as joint damping; with velocity feedforward)
    joint_ki: 15000                       # [N m/(rad s)] their integral (gravity), clamped to the effort
    wheel_armature: 0.002                 # [kg m^2] each wheel's geared rotor
    wheel_kp: 40                          # [N m/rad] the wheel servos (tracking the integrated velocity command)
    wheel_kd: 0.5                         # [N m s/rad] (implicit, with velocity feedforward)
    wheel_mass_kg: 0.1                    # [kg] each of the four wheels (part of the foot's mass)
    pad_radius_m: 0.004                   # [m] the array face's contact spheres at its corners
    body_clearance_m: 0.003               # [m] the foot body's bottom above the sole (wheels and array face touch first)
  magnet_plant:  # the arrays' lead screws and sensors (force from RobotFacts)
    moving_mass_kg: 1.2                   # [kg] the whole array (bar and magnets)
    supply_voltage_v: 12                  # [V] at |PWM| = pwm_max
    pwm_max: 255                          # [PWM counts] for the full supply voltage
    armature_resistance_ohm: 4            # [ohm] per motor
    motor_constant: 0.01                  # [N m/A] = V s/rad (Kt = Ke), per motor
    rotor_inertia_kgm2: 5e-08             # [kg m^2] rotor and gearbox input, at the motor shaft
    gear_ratio: 30                        # motor turns per screw turn
    screw_lead_m: 0.002                   # [m] of travel per screw turn
    screw_efficiency: 0.4                 # forward efficiency of the screw thread, (0, 1]
    coulomb_friction_n: 10                # [N] per side, load-independent part
    viscous_friction_n_s_per_m: 500       # [N s/m] per side
    motor_constant_scale: [1, 1]          # per side (left, right): multiplies Kt = Ke
    friction_scale: [1, 1]                # per side: multiplies both friction terms
    step_s: 0.0001                        # [s] internal integration step (semi-implicit Euler)
    sensor_noise_m: 1.5e-05               # [m] standard deviation of each reading's Gaussian noise
    sensor_resolution_m: 1e-05            # [m] quantisation step of the readings (0: none)
    sensor_range_min_m: 0                 # [m] a distance below this reads NaN
    sensor_range_max_m: 0.01              # [m] a distance above this reads NaN
  gyro_noise_rad_s: 0.002                 # [rad/s] white, per sample
  gyro_bias_rad_s: 0.003                  # [rad/s] constant per axis (signs from the seed)
  accel_noise_m_s2: 0.02                  # [m/s^2]
  accel_bias_m_s2: 0.05                   # [m/s^2]
  joint_encoder_resolution_rad: 0.0003834951969714103  # [rad] 14-bit absolute encoders
  magnet_ray_range_m: 0.03                # [m] beyond this below the array there is no steel for it
  magnet_samples: 3                       # per side of the array face: samples^2 points carry its pull
  fall_speed_m_s: 0.6                     # [m/s] a foot this fast is falling (the arm moves a foot at <= 0.4 m/s)
  airborne_s: 0.2                         # [s] no wheel or pad on steel this long: falling
