add_executable(pipeline_tests run_config_test.cpp)
target_link_libraries(pipeline_tests PRIVATE nr5g::pipeline GTest::gtest_main nr5g_warnings)
gtest_discover_tests(pipeline_tests)
