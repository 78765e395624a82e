# The paper's FR1 setup (sec. 4): n78 3.5 GHz, 60 kHz SCS, LoS, synchronised gNBs, Gaussian noise, UMa LoS path loss of Eq. 13.
# Every section and key: docs/configuration.md; robot_sim keys and defaults:
# config/scenarios/robot_sim_defaults.yaml (absent keys take the defaults).
name: paper_fr1
description: "The paper's FR1 setup (sec. 4): n78 3.5 GHz, 60 kHz SCS, LoS, synchronised gNBs, Gaussian noise, UMa LoS path loss of Eq. 13."
seed: 101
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

# Radio (gnb_emulator, ue_receiver) of paper_fr1 (paper sec. 4): n78 at 3.5 GHz, SCS 60 kHz,
# LoS only, Eq. 13 path loss, synchronised gNBs, each gNB alone in its PRS slot.
# Design and the choices the paper leaves open: docs/radio.md.

cells:                          # paper sec. 4: s1..s5, 25 m high
  - {id: 1, position_m: [800, -800], height_m: 25, n_id: 101, slot_offset: 0}
  - {id: 2, position_m: [-800, -800], height_m: 25, n_id: 102, slot_offset: 1}
  - {id: 3, position_m: [1000, 0], height_m: 25, n_id: 103, slot_offset: 2}
  - {id: 4, position_m: [-700, 700], height_m: 25, n_id: 104, slot_offset: 3}
  - {id: 5, position_m: [300, 900], height_m: 25, n_id: 105, slot_offset: 4}

radio:
  band: n78
  carrier_hz: 3.5e9
  scs_khz: 60
  fft_size: 2048                # 122.88 Msps: one sample = 2.44 m of range
  prs:                          # largest legal PRS in 100 MHz at 60 kHz: 132 PRBs = 95.04 MHz
    n_prb: 132
    comb: 6                     # K = 6, L = 6: every subcarrier once over the 6 symbols
    n_symbols: 6
    l_start: 0
    k_offset: 0
  epoch_hz: 25                  # the paper's 5G rate for FR1
  link:                         # macro cell; our statement, the paper gives none
    tx_power_dbm: 46            # over the 95 MHz PRS bandwidth
    gnb_antenna_gain_dbi: 15
    ue_antenna_gain_dbi: 0
    noise_figure_db: 7
    other_losses_db: 0

channel:
  mode: waveform                # measurement: ToA drawn from the bound (sweeps)
  seed: 11
  path_loss: {model: eq13}      # paper Eq. 13 (UMa LoS PL1 alone)
  shadowing: {enabled: false}   # the paper's signals follow the model exactly
  sync_error: {static_sigma_ns: 0, drift_sigma_ns: 0}   # "all stations synchronised"
  rssi_noise_db: 2.0            # stated RSSI measurement noise (no shadowing here)

ue_receiver:
  profile: default              # default | paper (whole-sample peak + GA)
  initial_position_m: [0, 0, 1] # the robot starts at the origin, antenna 1 m up
  min_gnbs: 3
  gate: {max_age_ms: 200, max_future_ms: 5}
  toa:
    oversample: 2               # IFFT of nextpow2(N_sc)·this; Newton does the sub-sample part
    first_path_rel_db: 10
    first_path_snr_db: 12
    search_back_ns: 300         # first path at most this before the strongest
    search_window_ns: 500       # +- around the expected delay (timing assistance)
    refine_iterations: 4
    min_snr_db: 10
    range_sigma_floor_m: 0.001       # 1 mm, ~5x the CRLB: at 1 cm the ranges were under-weighted 50x; at 0.1 mm the base tilt is worse (docs/estimation.md)
  multilateration:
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
  # interpolator: kriging       # kriging | idw; default kriging, the paper profile idw
  idw: {power: 2, radius_m: 50, prior_distance_m: 25}
  kriging: {sigma_db: 1.0, correlation_m: 37, radius_m: 100, neighbours: 16}   # no shadowing here: 1 dB of model error assumed
  solver: {search_radius_m: 25, grid_step_m: 2.5, min_gnbs: 2}   # R_s around the FEB estimate
  ga: {population: 200, elite_fraction: 0.05, generations: 20}   # paper sec. 3.4
  rssi_pose_hz: 3               # paper profile: GA + EKF rate
  publish_hz: 3                 # REM tile publication

profiles:
  paper:                        # what the paper did: whole-sample ToA peak + GA multilateration
    ue_receiver: {profile: paper}
    factor_graph: {coupling: loose, rssi_policy: swap}    # the EKF pose as the NR5G factor; RSSI swapped in
    rem_mapper: {profile: paper}                         # GA on the REM + smoothing EKF, IDW maps
