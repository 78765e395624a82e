# Test overlay, not a shipped scenario: field_fr2 in the TR 38.901 RMa world
# (docs/radio.md, "A TR 38.901 world"): per-link LoS state (Pr_LoS of Table
# 7.4.2-1, spatially consistent over 60 m), the barn a 6 m blocker, NLoS links
# with the RMa NLoS path loss, shadowing and a first-path excess delay, TDL-D
# (LoS, K from Table 7.5-6) / TDL-A (NLoS) taps with the lgDS-drawn delay
# spread, faded RSSI.
# Used by tests/gnb_emulator (channel_38901_test) and the emulator bench.
base: ../../config/scenarios/field_fr2.yaml
name: rma_38901_fr2
description: "Test overlay: field_fr2 in the TR 38.901 RMa world (LoS state, barn blocker, NLoS, TDL, faded RSSI)."
channel:
  environment: rma
  los_state: {enabled: true, barn_height_m: 6}
  nlos_zones: []                # the barn is a blocker now, not a hand-placed zone
  multipath: {model: tdl, tdl: {los_profile: tdl_d, nlos_profile: tdl_a, k_factor_from_table: true}}
  rssi_fast_fading: true
