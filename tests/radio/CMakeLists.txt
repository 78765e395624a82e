# Tests of the radio models, the gNB emulator core and the UE receiver core.
add_executable(radio_tests
  prs_test.cpp
  path_loss_test.cpp
  bounds_test.cpp
  toa_estimator_test.cpp
  multilateration_test.cpp
  ue_receiver_test.cpp
  gnb_emulator_test.cpp
  config_test.cpp
  glue_test.cpp)
target_link_libraries(radio_tests PRIVATE
  nr5g::ue_receiver_core nr5g::gnb_emulator_core nr5g::radio
  GTest::gtest_main nr5g_warnings)
target_compile_definitions(radio_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(radio_tests DISCOVERY_TIMEOUT 60)
