# End to end (issue 6): smoke through all seven processes over DDS (the
# launcher and deploy/stacks/experiment.yaml), checked against the batch runner.
add_executable(e2e_tests e2e_test.cpp)
target_link_libraries(e2e_tests PRIVATE nr5g::dds nr5g::evaluator_core nr5g_test_support GTest::gtest_main nr5g_warnings)
add_dependencies(e2e_tests robot_sim gnb_emulator ue_receiver pose_fusion factor_graph rem_mapper evaluator
  batch_runner nr5g_launch nr5g_report)
gtest_discover_tests(e2e_tests PROPERTIES TIMEOUT 240 PROCESSORS 2 RUN_SERIAL TRUE)
