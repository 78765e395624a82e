# The paper's FR2 setup (sec. 4): n257 29.5 GHz, the paper's non-standard 240 kHz PRS numerology, LoS, synchronised gNBs, Eq. 13 path loss.
# Everything the two paper scenarios share is in base/paper.yaml; this file
# adds the band. Every key: docs/configuration.md.
base: base/paper.yaml
name: paper_fr2
description: "The paper's FR2 setup (sec. 4): n257 29.5 GHz, the paper's non-standard 240 kHz PRS numerology, LoS, synchronised gNBs, Eq. 13 path loss."
seed: 102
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
  - "UE locked to network time: no UE clock error, absolute ToA (toa mode)"
  - "gNBs perfectly synchronised, no Tx/Rx timing error groups"
  - "LoS only: no NLoS, no multipath, no shadowing; path loss exactly the paper's Eq. 13"
  - "every gNB's PRS emulated at the epoch's antenna position (one position for all slots)"
  - "gNB positions known exactly; the map's prior is the emulator's own path-loss model"

# Radio (gnb_emulator, ue_receiver) of paper_fr2 (paper sec. 4): n257 at 29.5 GHz with the
# paper's SCS 240 kHz - NOT a legal PRS numerology (TS 38.211 7.4.1.7: 15-120 kHz),
# kept to reproduce the paper; field_fr2 uses the standard 120 kHz. docs/radio.md.

radio:
  band: n257
  carrier_hz: 29.5e9
  scs_khz: 240
  allow_nonstandard_scs: true  # the paper's setting, flagged
  fft_size: 4096                # 983.04 Msps: one sample = 0.305 m of range
  prs:                          # 132 PRBs at 240 kHz = 380.16 MHz (within 400 MHz)
    n_prb: 132
    comb: 6                     # K = 6, L = 6: every subcarrier once over the 6 symbols
    n_symbols: 6
    l_start: 0
    k_offset: 0
  epoch_hz: 35                  # the paper's 5G rate for FR2
  link:                         # macro cell; our statement, the paper gives none
    tx_power_dbm: 40            # over the 380 MHz PRS bandwidth
    gnb_antenna_gain_dbi: 24    # beamformed array toward the UE
    ue_antenna_gain_dbi: 5
    noise_figure_db: 10
    other_losses_db: 0

channel:
  seed: 12                      # the channel's random draws
