# Estimation tests: pose_fusion EKF and factor_graph smoother (DDS-free cores),
# on synthetic data from robot_sim; efficiency against the evaluator's PCRB. Benchmarks live in services/*/bench.
add_executable(estimation_tests
  ekf_test.cpp
  factor_jacobian_test.cpp
  marginalization_test.cpp
  preintegration_test.cpp
  replay_ekf_test.cpp
  smoother_test.cpp)
target_link_libraries(estimation_tests PRIVATE
  nr5g::factor_graph_core nr5g::nav nr5g::robot_sim_core nr5g::evaluator_core GTest::gtest_main
  nr5g_warnings)
gtest_discover_tests(estimation_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
