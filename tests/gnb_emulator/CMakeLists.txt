# gnb_emulator's core (nr5g::gnb_emulator_core): slots, link budget, NLoS
# zones, outages, shadowing, epoch scheduling and the per-epoch bound; the
# TR 38.901 world (LoS state, barn, NLoS, TDL, fast-faded RSSI); the timing
# errors (UE clock, TEGs, slot geometry, survey error).
add_executable(gnb_emulator_tests
  gnb_emulator_test.cpp
  channel_38901_test.cpp
  epoch_scheduler_test.cpp
  timing_errors_test.cpp)
target_link_libraries(gnb_emulator_tests PRIVATE
  nr5g::gnb_emulator_core nr5g::radio nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(gnb_emulator_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios"
  NR5G_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(gnb_emulator_tests DISCOVERY_TIMEOUT 60)
