# rem_mapper core tests (the BEB: REM layers, interpolation, persistence,
# RSSI positioning). The generic GA's tests: tests/common; ue_receiver's GA
# fix on it: tests/ue_receiver.
add_executable(rem_mapper_tests
  rem_map_test.cpp
  rem_interpolation_test.cpp
  rem_persistence_test.cpp
  rem_positioning_test.cpp)
target_link_libraries(rem_mapper_tests PRIVATE nr5g::rem_mapper_core GTest::gtest_main nr5g_warnings)
target_compile_definitions(rem_mapper_tests PRIVATE
  NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(rem_mapper_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
