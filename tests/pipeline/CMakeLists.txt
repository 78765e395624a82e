add_executable(pipeline_tests run_config_test.cpp nodes_test.cpp)
target_link_libraries(pipeline_tests PRIVATE nr5g::pipeline nr5g::pose_fusion_core nr5g_test_support
  GTest::gtest_main nr5g_warnings)
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
