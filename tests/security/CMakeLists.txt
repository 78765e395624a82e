# DDS-Security (issue 18, items 1-2; docs/deploy.md, "DDS-Security"): the
# files `./nr5g security init` makes, and what a secure stack refuses, over
# DDS on loopback.
add_executable(security_tests security_test.cpp)
target_link_libraries(security_tests PRIVATE nr5g::dds nr5g_test_netns nr5g_test_support GTest::gtest_main nr5g_warnings)
set(security_dirs ${CMAKE_CURRENT_BINARY_DIR}/dirs)
target_compile_definitions(security_tests PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}"
  NR5G_SECURITY_TEST_DIR="${security_dirs}")
add_dependencies(security_tests nr5g_security_xml nr5g_launch robot_sim evaluator nr5g_cyclone_sub)
# Two directories made once per ctest run (ours, and another CA's), then read
# by every test.
add_test(NAME security_init COMMAND sh -c
  "rm -rf '${security_dirs}' && '${NR5G_SOURCE_DIR}/deploy/security/init.sh' '$<TARGET_FILE:nr5g_security_xml>' '${security_dirs}/ours' && '${NR5G_SOURCE_DIR}/deploy/security/init.sh' '$<TARGET_FILE:nr5g_security_xml>' '${security_dirs}/theirs'")
set_tests_properties(security_init PROPERTIES FIXTURES_SETUP security_dirs TIMEOUT 120)
gtest_discover_tests(security_tests PROPERTIES TIMEOUT 120 PROCESSORS 2 FIXTURES_REQUIRED security_dirs)
# The whole experiment stack twice, plain and secure (~25 s): label slow.
add_executable(security_stack_tests security_stack_test.cpp)
target_link_libraries(security_stack_tests PRIVATE nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(security_stack_tests PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}"
  NR5G_SECURITY_TEST_DIR="${security_dirs}")
add_dependencies(security_stack_tests nr5g_launch robot_sim gnb_emulator pru ue_receiver pose_fusion factor_graph
  rem_mapper evaluator)
add_test(NAME SecurityStack.SecureExperimentEqualsPlain COMMAND security_stack_tests)
set_tests_properties(SecurityStack.SecureExperimentEqualsPlain PROPERTIES TIMEOUT 300 PROCESSORS 2 RUN_SERIAL TRUE
  FIXTURES_REQUIRED security_dirs LABELS "dds;slow")
