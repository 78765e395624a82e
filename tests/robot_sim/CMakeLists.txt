add_executable(robot_sim_core_tests
  config_test.cpp
  csv_log_test.cpp
  imu_model_test.cpp
  sim_source_test.cpp
  terrain_test.cpp
  trajectory_test.cpp
  wheel_odom_model_test.cpp)
target_link_libraries(robot_sim_core_tests PRIVATE nr5g::robot_sim_core GTest::gtest_main nr5g_warnings)
gtest_discover_tests(robot_sim_core_tests)
