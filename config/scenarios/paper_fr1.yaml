# The paper's FR1 setup (sec. 4): n78 3.5 GHz, 60 kHz SCS, LoS, synchronised gNBs, Gaussian noise, UMa LoS path loss of Eq. 13.
# Everything the two paper scenarios share is in base/paper.yaml; this file
# adds the band. Every key: docs/configuration.md.
base: base/paper.yaml
name: paper_fr1
description: "The paper's FR1 setup (sec. 4): n78 3.5 GHz, 60 kHz SCS, LoS, synchronised gNBs, Gaussian noise, UMa LoS path loss of Eq. 13."
seed: 101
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

# Radio (gnb_emulator, ue_receiver) of paper_fr1 (paper sec. 4): n78 at 3.5 GHz, SCS 60 kHz,
# LoS only, Eq. 13 path loss, synchronised gNBs, each gNB alone in its PRS slot.
# Design and the choices the paper leaves open: docs/radio.md.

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
  seed: 11                      # the channel's random draws
