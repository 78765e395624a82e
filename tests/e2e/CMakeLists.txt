# End to end (issue 6): smoke through all seven processes over DDS (the
# launcher and deploy/stacks/experiment.yaml), checked against the batch runner.
add_executable(e2e_tests e2e_test.cpp)
target_link_libraries(e2e_tests PRIVATE nr5g::dds nr5g::evaluator_core nr5g_test_support GTest::gtest_main nr5g_warnings)
add_dependencies(e2e_tests robot_sim gnb_emulator ue_receiver pose_fusion factor_graph rem_mapper evaluator
  batch_runner nr5g_launch nr5g_report)
# One ctest entry for the whole binary: its four tests share one DDS run and
# one batch run (SetUpTestSuite); discovered one by one, ctest would run the
# stack four times.
add_test(NAME e2e_smoke_all_seven_processes COMMAND e2e_tests)
set_tests_properties(e2e_smoke_all_seven_processes PROPERTIES TIMEOUT 480 PROCESSORS 2 RUN_SERIAL TRUE)
