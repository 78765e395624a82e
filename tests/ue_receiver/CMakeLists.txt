# ue_receiver's core (nr5g::ue_receiver_core): ToA estimation, least-squares
# and GA multilateration (pinned on the generic GA), input gating, epoch
# assembly, the NLoS evidence and detector, its scenario section.
# gnb_emulator_core only as the signal source (ue_receiver_test.cpp) and for
# its TDL tables (nlos_evidence_test.cpp).
add_executable(ue_receiver_tests
  toa_estimator_test.cpp
  nlos_evidence_test.cpp
  multilateration_test.cpp
  ue_receiver_test.cpp
  epoch_assembler_test.cpp
  config_test.cpp
  genetic_fix_test.cpp)
target_link_libraries(ue_receiver_tests PRIVATE
  nr5g::ue_receiver_core nr5g::gnb_emulator_core nr5g::radio nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(ue_receiver_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(ue_receiver_tests DISCOVERY_TIMEOUT 60)
