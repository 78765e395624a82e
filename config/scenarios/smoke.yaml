# A short run for tests: the start of the paper_fr1 world (60 s).
# Every section and key: docs/configuration.md; robot_sim keys and defaults:
# config/scenarios/robot_sim_defaults.yaml (absent keys take the defaults).
name: smoke
description: "A short run for tests: the start of the paper_fr1 world (60 s)."
seed: 7
# Monte Carlo drops (./nr5g eval, docs/evaluation.md "Monte Carlo evaluation"):
# a drop seeds every random stream from its drop seed; `seed` above and
# channel.seed stay what a plain run uses. Settings may only be chosen on the
# tuning seeds; the evaluation seeds only score. The two must be disjoint.
seeds:
  tuning: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  evaluation: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010,
               1011, 1012, 1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020,
               1021, 1022, 1023, 1024, 1025, 1026, 1027, 1028, 1029, 1030]
# What this scenario idealises (one string an item): printed beside every
# figure it produces (report.md, the Monte Carlo summary).
idealisations:
  - "a short test scenario: UE locked to network time, gNBs synchronised, LoS only, Eq. 13 path loss"
  - "gNB positions known exactly; the map's prior is the emulator's own path-loss model"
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

ue:
  lever_arm_m: [0, 0, 1]       # UE antenna 1 m above the base (paper sec. 4)

# Radio (gnb_emulator, ue_receiver) of smoke: a small, fast FR1 setting for pipeline
# checks (30 kHz, 52 PRBs, comb 4 x 4 symbols, 10 Hz), LoS only, Eq. 13.

cells:                          # paper sec. 4: s1..s5, 25 m high
  - {id: 1, position_m: [800, -800], height_m: 25, n_id: 101, slot_offset: 0}
  - {id: 2, position_m: [-800, -800], height_m: 25, n_id: 102, slot_offset: 1}
  - {id: 3, position_m: [1000, 0], height_m: 25, n_id: 103, slot_offset: 2}
  - {id: 4, position_m: [-700, 700], height_m: 25, n_id: 104, slot_offset: 3}
  - {id: 5, position_m: [300, 900], height_m: 25, n_id: 105, slot_offset: 4}
radio:
  band: n78
  carrier_hz: 3.5e9
  scs_khz: 30
  fft_size: 1024
  prs: {n_prb: 52, comb: 4, n_symbols: 4, l_start: 2, k_offset: 1}   # 18.72 MHz
  epoch_hz: 10
  link: {tx_power_dbm: 46, gnb_antenna_gain_dbi: 15, ue_antenna_gain_dbi: 0, noise_figure_db: 7}

channel:
  mode: waveform
  seed: 3
  path_loss: {model: eq13}
  rssi_noise_db: 2.0

ue_receiver:
  initial_position_m: [0, 0, 1]
  multilateration:
    z_prior: {mode: fixed, z_m: 1.0, sigma_m: 1.0}   # antenna 1 m above terrain; +-1 m covers the relief

rem_mapper:                     # the BEB (docs/rem_mapper.md): REMs + RSSI positioning
  profile: default              # default (disc posterior, every epoch) | paper (GA + EKF at rssi_pose_hz)
  area: auto                    # auto: bounding box of gNBs and field + margin_m; or [x0, x1, y0, y1] m
  margin_m: 50
  resolution_m: 5               # REM cell size
  tile_cells: 64                # tile edge (64 x 64 = 4096 = IDL MAX_TILE_CELLS)
  rssi_range_dbm: [-160, 0]     # outside: rejected (counted)
  # The map's prior: the mapper's own model, never the emulator's channel:.
  path_loss: {model: eq13}
  rssi_sigma_db: 2.0            # the RSSI noise it assumes
  # interpolator: kriging       # kriging | idw (the paper overlay below)
  idw: {power: 2, radius_m: 50, prior_distance_m: 25}
  kriging: {sigma_db: 1.0, correlation_m: 37, radius_m: 100, neighbours: 16}   # no shadowing here: 1 dB of model error assumed
  solver: {search_radius_m: 25, grid_step_m: 2.5, min_gnbs: 2}   # R_s around the FEB estimate
  ga: {population: 200, elite_fraction: 0.05, generations: 20}   # paper sec. 3.4
  rssi_pose_hz: 3               # paper profile: GA + EKF rate
  publish_hz: 3                 # REM tile publication

profiles:
  paper:                        # what the paper did: whole-sample ToA peak + GA multilateration
    ue_receiver: {toa: {method: whole_sample}, multilateration: {solver: genetic}}
    factor_graph: {coupling: loose, rssi_policy: swap}    # the EKF pose as the NR5G factor; RSSI swapped in
    rem_mapper: {profile: paper, interpolator: idw}      # GA on the REM + smoothing EKF, IDW maps
