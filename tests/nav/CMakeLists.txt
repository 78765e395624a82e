# The estimation kernel (common/nav) alone: no simulator, no DDS.
add_executable(nav_tests validate_test.cpp)
target_link_libraries(nav_tests PRIVATE nr5g::nav GTest::gtest_main nr5g_warnings)
gtest_discover_tests(nav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
