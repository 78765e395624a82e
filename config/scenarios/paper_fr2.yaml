# The paper's FR2 setup (sec. 4): n257 29.5 GHz, the paper's non-standard 240 kHz PRS numerology, LoS, synchronised gNBs, Eq. 13 path loss.
# Every section and key: docs/configuration.md; robot_sim keys and defaults:
# config/scenarios/robot_sim_defaults.yaml (absent keys take the defaults).
name: paper_fr2
description: "The paper's FR2 setup (sec. 4): n257 29.5 GHz, the paper's non-standard 240 kHz PRS numerology, LoS, synchronised gNBs, Eq. 13 path loss."
seed: 102
robot_id: 1
duration_s: 0              # 0: the whole trajectory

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
