# factor_graph's smoother, its factors and preintegration (a DDS-free core), on
# synthetic data from robot_sim (tests/support/synthetic.hpp); efficiency
# against the evaluator's PCRB. The EKF's tests are the kernel's (tests/nav).
# Benchmarks live in services/*/bench.
add_executable(factor_graph_tests
  factor_jacobian_test.cpp
  marginalization_test.cpp
  preintegration_test.cpp
  smoother_test.cpp)
target_link_libraries(factor_graph_tests PRIVATE
  nr5g::factor_graph_core nr5g::nav nr5g::robot_sim_core nr5g::evaluator_core nr5g_test_support GTest::gtest_main
  nr5g_warnings)
gtest_discover_tests(factor_graph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
