# rma_fr2: the paper's field and five gNBs at FR2 (n257, 380 MHz PRS) in the
# world a real rural 5G network gives (docs/radio.md, "Realistic scenarios"):
# the TR 38.901 RMa LoS state per link (spatially consistent; about 6 in 10
# links NLoS at ~1 km), the barn a 6 m blocker that diffracts, RMa NLoS path
# loss and shadowing, NLoS first-path excess delay, TDL-D/TDL-A multipath,
# faded RSSI, 2 ns gNB sync error with drift, Tx/Rx TEGs, a tracked UE clock
# (DL-TDoA: no absolute ToA), each gNB at its own slot, gNB positions known to
# a survey. Nothing here was chosen on its evaluation seeds.
base: field_fr2.yaml
name: rma_fr2
description: "Realistic FR2: TR 38.901 RMa LoS/NLoS, TDL, faded RSSI, sync error, TEGs, UE clock (TDoA), surveyed gNBs."
seed: 302

# What this world still idealises (one string an item): printed beside every
# figure it produces (report.md, the Monte Carlo summary).
idealisations:
  - "NLoS first-path excess delay from the NLoS delay-spread statistics (pessimistic; TR 38.901 7.6.9 not used)"
  - "no cross-correlation of the large-scale parameters; small-scale fading independent per epoch"
  - "one trajectory: a drop varies the noise and the world's draws, not the path"
  - "the PCRB is genie-aided on LoS/NLoS and uses the Gaussian of the log-normal excess's Fisher information"
  - "38.901 gives no RMa delay-spread statistics at FR2: a fixed 32 ns delay spread"

channel:
  seed: 32
  environment: rma
  shadowing: {enabled: true, sigma_db: 0, correlation_m: 0, sinusoids: 64}   # the model's: LoS 4 dB/37 m, NLoS 8 dB/120 m
  los_state: {enabled: true, stochastic: true, correlation_m: 0, barn_height_m: 6, blockers_diffract: true}
  nlos_zones: []                # the barn is a blocker and the LoS state is drawn: no hand-placed zones
  outages: []                   # no scripted outage: the evaluation scores the network as it is
  # 38.901 gives RMa delay-spread statistics up to 7 GHz only: a fixed DS here.
  multipath: {model: tdl, tdl: {los_profile: tdl_d, nlos_profile: tdl_a, delay_spread_ns: 32, k_factor_from_table: true}}
  rssi_fast_fading: true
  rssi_noise_db: 1.0            # the receiver's RSSI measurement noise; fading is modelled now
  ue_clock:                     # a TCXO under network tracking (AFC + DL timing loop)
    offset_sigma_ns: 100        # what the serving-cell timing and the prior position leave unknown
    frequency_sigma_ppb: 20     # residual after AFC (3GPP: within +-100 ppb of the carrier)
    frequency_time_constant_s: 10
    tracking_time_constant_s: 1 # stationary x: 19 ns (5.7 m), common to every gNB
  teg: {gnb_tx_sigma_ns: 2, ue_rx_sigma_ns: 2}   # residual timing error groups after calibration
  slot_geometry: slot           # each gNB's PRS at its own slot and antenna position
  survey_error: {horizontal_sigma_m: 0.5, vertical_sigma_m: 0.5}   # mast antennas surveyed to ~0.5 m

ue_receiver:
  multilateration:
    mode: tdoa                  # the UE clock is unknown: ranges carry a common bias
    nlos_weighting: {enabled: true}   # the NLoS score as the mixture's mean and σ (docs/estimation.md)
  nlos:                         # FR2's own NLoS score: `nlos_evidence -s rma_fr2 --set tuning --fit`
    logistic: {intercept: 5.4468, first_path_rel_db: -0.15215, strongest_delay_ns: -0.024793,
               rms_delay_spread_ns: 0.047759, log10_kurtosis: 3.1679, snr_out_db: -0.38993}

factor_graph:
  robust_loss: huber            # the default; field_* chose `none` on a scored seed
  # nlos_weighting stays off: on rma_fr1's tuning drops it sharpened the smoother
  # once running (p90 23.6 -> 19.9 m) but started it later (availability 0.78 -> 0.50)

pose_fusion:
  heading_init_max_sigma_rad: 0.10    # rma_fr1 tuning seeds: 0.06 waits for 40-80 % of the run

rem_mapper:                     # the prior a mapper would assume for rural macro cells
  path_loss: {model: rma_los, building_height_m: 5, street_width_m: 20}
  multipath_taps_db: [-10]      # some diffuse power, not the emulator's TDL
  rssi_sigma_db: 4.0            # RMa LoS shadowing sigma: the map's residual spread
