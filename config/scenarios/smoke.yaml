# A short run for tests: the start of the paper_fr1 world (60 s).
# Every section and key: docs/configuration.md; robot_sim keys and defaults:
# config/scenarios/robot_sim_defaults.yaml (absent keys take the defaults).
name: smoke
description: "A short run for tests: the start of the paper_fr1 world (60 s)."
seed: 7
robot_id: 1
duration_s: 60              # 0: the whole trajectory

world:
  field_x_m: [-60, 60]
  field_y_m: [-45, 45]
  terrain:
    enabled: true

trajectory:
  max_speed_mps: 1.0
  max_accel_mps2: 0.5
  max_lateral_accel_mps2: 0.3
  start_still_s: 5.0

imu:
  rate_hz: 200.0
  noise: true

wheel_odom:
  rate_hz: 50.0
  noise: true

ground_truth:
  rate_hz: 200.0
