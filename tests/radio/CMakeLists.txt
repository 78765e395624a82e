# The radio kernel (common/radio, nr5g::radio): PRS per TS 38.211, path loss
# and link budget, the bounds, its scenario sections. The gNB emulator's and
# the UE receiver's tests: tests/gnb_emulator, tests/ue_receiver.
add_executable(radio_tests
  prs_test.cpp
  path_loss_test.cpp
  large_scale_test.cpp
  bounds_test.cpp
  cell_guard_test.cpp
  config_test.cpp)
target_link_libraries(radio_tests PRIVATE nr5g::radio nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(radio_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(radio_tests DISCOVERY_TIMEOUT 60)
