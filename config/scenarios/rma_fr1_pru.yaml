# rma_fr1_pru: rma_fr1's world with a positioning reference unit (3GPP
# Rel-18 PRU; docs/radio.md, "The PRU"): a static receiver on the barn roof
# that hears the same PRS through the same world and publishes per-gNB
# corrections (nr5g/pru_corrections), which ue_receiver applies to its ranges.
# The PRU's truth (survey error, its Rx TEG) is channel.pru; what the system
# knows of it (surveyed point, its filter) is pru:. Nothing here was chosen on
# its evaluation seeds.
base: rma_fr1.yaml
name: rma_fr1_pru
description: "rma_fr1 with a PRU on the barn roof: per-gNB differential corrections of sync error and Tx TEG."
seed: 301

idealisations:
  - "NLoS first-path excess delay from the NLoS delay-spread statistics (pessimistic; TR 38.901 7.6.9 not used)"
  - "no cross-correlation of the large-scale parameters; small-scale fading independent per epoch (also at the static PRU, whose multipath therefore averages out)"
  - "one trajectory: a drop varies the noise and the world's draws, not the path"
  - "the PCRB is genie-aided on LoS/NLoS and uses the Gaussian of the log-normal excess's Fisher information"
  - "the PRU's LoS state is the RMa field's at its position (TR 38.901 gives no height gain: a mast would fare no better)"
  - "the PRU's corrections reach the UE without loss, one PRS epoch after its measurement (no LPP / backhaul latency model)"

# The PRU: on the barn roof ridge (the barn x [-6, 6], y [-8, 8], 6 m high),
# antenna 1.5 m above it. Why there: the centre of the field (the robot is
# never more than ~75 m away, so what the PRU shares with the UE decorrelates
# least), above the barn's own blockage (the barn cannot cut its links), on
# the farm's one building (power and backhaul to the MEC).
pru:
  enabled: true
  id: 900                       # robot_id of its PRS on nr5g/prs, key of nr5g/pru_corrections
  surveyed_position_m: [0.0, 0.0, 7.5]
  every_n_epochs: 25              # 1 Hz at 25 Hz PRS epochs
  filter:                       # per gNB: constant + Gauss-Markov drift (its own model, not the channel's)
    initial_sigma_m: 1.0        # a few ns of sync + Tx TEG after calibration; 1.0 not 1.5: tuning seeds 1-3
    drift_sigma_m: 0.5
    drift_time_constant_s: 100
    range_sigma_floor_m: 0.05
  gate: {max_nlos_score: 0.3, innovation_sigmas: 4.0, min_gnbs: 3}   # 0.3 not 0.5: tuning seeds 1-3 of rma_fr1 (docs/results/2026-12-18-pru.md)

channel:
  pru:                          # the PRU's truth (gnb_emulator only)
    survey_error: {horizontal_sigma_m: 0.02, vertical_sigma_m: 0.03}   # an RTK-surveyed antenna
    rx_teg_sigma_ns: 2          # its own Rx TEG (a PRU is a UE)

ue_receiver:
  pru_corrections:
    enabled: true
    max_age_ms: 3000            # three PRU epochs
    age_sigma_m_per_sqrt_s: 0.04
    decorrelation_sigma_m: 0.05
    decorrelation_sigma_per_100m: 0.05
    max_correction_m: 30

profiles:
  paper:                        # the paper's GA fix has no clock state: relative corrections cannot apply
    ue_receiver: {pru_corrections: {enabled: false}}
