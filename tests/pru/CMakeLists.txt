# The PRU (docs/radio.md, "The PRU"): its emulation in gnb_emulator's core,
# the pru core's corrections against the emulator's truth, ue_receiver
# applying them (the table and the node).
add_executable(pru_tests pru_emulation_test.cpp pru_corrector_test.cpp pru_apply_test.cpp)
target_link_libraries(pru_tests PRIVATE nr5g::pipeline nr5g::pru_core nr5g_test_support GTest::gtest_main
  nr5g_warnings)
target_compile_definitions(pru_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(pru_tests DISCOVERY_TIMEOUT 60)
