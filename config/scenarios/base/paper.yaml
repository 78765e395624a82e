# What paper_fr1 and paper_fr2 share (the paper's sec. 4): the field, the
# trajectory, the sensors, the five gNBs, the channel model and every
# estimator and mapper setting. A scenario names it with `base:` and adds
# only what differs (the band, the 5G rate, the seeds): its keys are merged
# over these (maps key by key, lists replaced). docs/configuration.md.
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

ue:
  lever_arm_m: [0, 0, 1]       # UE antenna 1 m above the base (paper sec. 4)

# The five gNBs of paper sec. 4; the band and link budget are in each scenario.
cells:                          # paper sec. 4: s1..s5, 25 m high
  - {id: 1, position_m: [800, -800], height_m: 25, n_id: 101, slot_offset: 0}
  - {id: 2, position_m: [-800, -800], height_m: 25, n_id: 102, slot_offset: 1}
  - {id: 3, position_m: [1000, 0], height_m: 25, n_id: 103, slot_offset: 2}
  - {id: 4, position_m: [-700, 700], height_m: 25, n_id: 104, slot_offset: 3}
  - {id: 5, position_m: [300, 900], height_m: 25, n_id: 105, slot_offset: 4}

channel:
  mode: waveform                # measurement: ToA drawn from the bound (sweeps)
  path_loss: {model: eq13}      # paper Eq. 13 (UMa LoS PL1 alone)
  shadowing: {enabled: false}   # the paper's signals follow the model exactly
  sync_error: {static_sigma_ns: 0, drift_sigma_ns: 0}   # "all stations synchronised"
  rssi_noise_db: 2.0            # stated RSSI measurement noise (no shadowing here)

ue_receiver:
  initial_position_m: [0, 0, 1] # the robot starts at the origin, antenna 1 m up
  min_gnbs: 3
  gate: {max_age_ms: 200, max_future_ms: 5}
  toa:
    # method: first_path        # first_path | whole_sample (the paper overlay below)
    oversample: 2               # IFFT of nextpow2(N_sc)·this; Newton does the sub-sample part
    first_path_rel_db: 10
    first_path_snr_db: 12
    search_back_ns: 300         # first path at most this before the strongest
    search_window_ns: 500       # +- around the expected delay (timing assistance)
    refine_iterations: 4
    min_snr_db: 10
    range_sigma_floor_m: 0.001       # 1 mm, ~5x the CRLB: at 1 cm the ranges were under-weighted 50x; at 0.1 mm the base tilt is worse (docs/results/2026-12-17-estimation-measurements.md)
  multilateration:
    # solver: least_squares     # least_squares | genetic (the paper overlay below)
    mode: toa                   # toa | tdoa (unknown UE clock)
    z_prior: {mode: fixed, z_m: 1.0, sigma_m: 1.0}   # antenna 1 m above terrain; relief -0.7..+0.1 m: +-1 m covers it
    huber_k: 0                  # 0: plain weighted LS (Huber hurt on field_*: docs/radio.md)
    max_iterations: 20
  ga:                           # `paper` profile (docs/radio.md: why these numbers)
    population: 200
    elite_fraction: 0.05
    crossover_fraction: 0.8
    generations: 100
    stall_generations: 25
    search_radius_m: 30
    z_range_m: [-10, 30]
    fitness_cov_scale: 1.0

rem_mapper:                     # the BEB (docs/rem_mapper.md): REMs + RSSI positioning
  profile: default              # default (disc posterior, every epoch) | paper (GA + EKF at rssi_pose_hz)
  area: auto                    # auto: bounding box of gNBs and field + margin_m; or [x0, x1, y0, y1] m
  margin_m: 50
  resolution_m: 5               # REM cell size
  tile_cells: 64                # tile edge (64 x 64 = 4096 = IDL MAX_TILE_CELLS)
  rssi_range_dbm: [-160, 0]     # outside: rejected (counted)
  # The map's prior: the mapper's own model, never the emulator's channel:
  # (tests/pipeline/knowledge_boundary_test.cpp). paper_* keep the paper's: Eq. 13.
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
