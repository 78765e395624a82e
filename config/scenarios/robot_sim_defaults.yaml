# robot_sim sections of a scenario file, every key with its default.
# Copy what you need into a scenario (paper_fr1.yaml, ...); absent keys take
# these defaults. Design and units: docs/robot_sim.md.

seed: 42                      # top level; per-sensor random streams derive from it

world:                        # paper sec. 4, Fig. 5: 120 x 90 m field, W origin at the start
  field_x_m: [-60, 60]        # [min, max], x east
  field_y_m: [-45, 45]        # [min, max], y north
  barn_x_m: [-6, 6]           # the barn joining the halves; must contain (0, 0)
  barn_y_m: [-8, 8]
  terrain:
    enabled: true             # false: flat ground z = 0
    zero_at_origin: true      # offset the relief so that h(0, 0) = 0
    waves:                    # z = sum A sin(2 pi / lambda (x cos d + y sin d) + phase)
      - {amplitude_m: 0.20, wavelength_m: 80, direction_deg: 20, phase_deg: 30}
      - {amplitude_m: 0.15, wavelength_m: 45, direction_deg: 110, phase_deg: 75}
      - {amplitude_m: 0.10, wavelength_m: 25, direction_deg: 60, phase_deg: 140}
      - {amplitude_m: 0.05, wavelength_m: 30, direction_deg: 150, phase_deg: 200}

trajectory:
  max_speed_mps: 1.0          # Husky-like
  max_accel_mps2: 0.5         # |longitudinal acceleration|
  max_lateral_accel_mps2: 0.3 # curvature speed limit v^2 |kappa|
  start_still_s: 5.0          # still at the start (IMU / heading initialisation)
  end_still_s: 2.0
  edge_margin_m: 3.0          # the path must stay this far inside the field
  right_corner_radius_m: 10.0 # right half (solar panels): large-radius corners
  left_corner_radius_m: 3.0   # left half (open, fences): tight corners
  transition_length_m: 4.0    # clothoid into and out of each corner
  weave_amplitude_m: 1.0      # weave along the panel rows (east edge), 0: none
  weave_half_period_m: 10.0
  weave_radius_m: 12.0

imu:                          # industrial MEMS (Xsens MTi-30 / 3DM-GX5-25 class)
  rate_hz: 200.0
  noise: true                 # false: exact truth values
  accelerometer_noise_density: 1.0e-3   # m/s^2/sqrt(Hz)  (sigma_d = density * sqrt(rate))
  gyroscope_noise_density: 2.0e-4       # rad/s/sqrt(Hz)
  accelerometer_random_walk: 1.0e-4     # m/s^3/sqrt(Hz)  (per step: rw / sqrt(rate))
  gyroscope_random_walk: 2.0e-5         # rad/s^2/sqrt(Hz)
  accelerometer_bias_sigma0: 0.02       # m/s^2, initial bias 1-sigma
  gyroscope_bias_sigma0: 2.0e-3         # rad/s

wheel_odom:                   # skid-steer wheel odometry
  rate_hz: 50.0
  noise: true                 # false: exact body velocity and rate
  v_noise_mps: 0.01           # white noise per sample on each of v_x, v_y, v_z
  w_noise_radps: 0.005        # white noise per sample on each rate axis
  slip_scale_mean: -0.01      # v_x scale error, Ornstein-Uhlenbeck: mean
  slip_scale_sigma: 0.02      #   stationary 1-sigma
  slip_scale_tau_s: 10.0      #   correlation time (also for the yaw scale)
  turn_slip_per_radps: 0.05   # extra v_x loss per rad/s of |w_z|
  yaw_scale_sigma: 0.02       # w_z scale error (OU, mean 0)
  v_sigma_mps: 0.05           # stated 1-sigma the consumer should assume
  w_sigma_radps: 0.02

ground_truth:
  rate_hz: 200.0
