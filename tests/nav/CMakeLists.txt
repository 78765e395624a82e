# The estimation kernel (common/nav): input validation, the INS EKF and its
# late-input replay. No DDS; robot_sim_core only for synthetic data
# (tests/support/synthetic.hpp).
add_executable(nav_tests validate_test.cpp ekf_test.cpp replay_ekf_test.cpp nlos_weighting_test.cpp)
target_link_libraries(nav_tests PRIVATE nr5g::nav nr5g::robot_sim_core nr5g_test_support GTest::gtest_main
  nr5g_warnings)
gtest_discover_tests(nav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
