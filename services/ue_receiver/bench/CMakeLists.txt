# ue_receiver_bench: per-epoch ToA (5 gNBs) and LS vs GA multilateration.
add_executable(ue_receiver_bench ue_receiver_bench.cpp)
target_link_libraries(ue_receiver_bench PRIVATE
  nr5g::ue_receiver_core nr5g::gnb_emulator_core benchmark::benchmark nr5g_warnings)

# nlos_evidence: the NLoS detector's ROC against the emulator's labels, and
# the fit of its settings on the tuning seeds (docs/radio.md, "NLoS evidence").
add_executable(nlos_evidence nlos_evidence.cpp)
target_link_libraries(nlos_evidence PRIVATE
  nr5g::pipeline nr5g::ue_receiver_core nr5g::gnb_emulator_core nr5g::robot_sim_core CLI11::CLI11 nr5g_warnings)
