# DDS-Security (issue 18, items 1-2; docs/deploy.md, "DDS-Security"): the
# files `./nr5g security init` makes, and what a secure stack refuses, over
# DDS on loopback.
add_executable(security_tests security_test.cpp)
target_link_libraries(security_tests PRIVATE nr5g::dds nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(security_tests PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}")
add_dependencies(security_tests nr5g_security_xml nr5g_launch robot_sim evaluator nr5g_cyclone_sub)
gtest_discover_tests(security_tests PROPERTIES TIMEOUT 120 PROCESSORS 2)
