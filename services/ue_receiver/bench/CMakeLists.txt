# ue_receiver_bench: per-epoch ToA (5 gNBs) and LS vs GA multilateration.
add_executable(ue_receiver_bench ue_receiver_bench.cpp)
target_link_libraries(ue_receiver_bench PRIVATE
  nr5g::ue_receiver_core nr5g::gnb_emulator_core benchmark::benchmark nr5g_warnings)
