# Two "hosts" in two network namespaces joined by a veth pair (created and
# removed by the tests; root). DDS over UDP only; heavy: the whole stack runs.
add_executable(nr5g_topic_probe probe.cpp)
target_link_libraries(nr5g_topic_probe PRIVATE nr5g::dds CLI11::CLI11 nr5g_warnings)

# The impaired link (issue 13): this kernel has no sch_netem, so a user-space
# layer-2 bridge delays, jitters and drops frames between two veths. The
# per-packet model has no sockets and is unit-tested on its own.
add_library(nr5g_link_impairment STATIC link_impairment.cpp)
target_include_directories(nr5g_link_impairment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nr5g_link_impairment PRIVATE nr5g_warnings)
add_executable(nr5g_link_emulator link_emulator.cpp)
target_link_libraries(nr5g_link_emulator PRIVATE nr5g_link_impairment CLI11::CLI11 nr5g_warnings)
add_executable(link_impairment_tests link_impairment_test.cpp)
target_link_libraries(link_impairment_tests PRIVATE nr5g_link_impairment GTest::gtest_main nr5g_warnings)
add_test(NAME link_impairment_model COMMAND link_impairment_tests)
# One process, no DDS, no root: a unit test (labels per test in this folder).
set_tests_properties(link_impairment_model PROPERTIES LABELS unit)
add_dependencies(unit_tests link_impairment_tests)

add_executable(multihost_tests multihost_test.cpp)
target_link_libraries(multihost_tests PRIVATE nr5g_test_netns nr5g_test_support nr5g::evaluator_core GTest::gtest_main
  nr5g_warnings)
target_compile_definitions(multihost_tests PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}")
add_dependencies(multihost_tests nr5g_topic_probe nr5g_launch robot_sim gnb_emulator ue_receiver pose_fusion
  factor_graph evaluator nr5g_link_emulator)
if(TARGET rem_mapper)
  add_dependencies(multihost_tests rem_mapper)
endif()

# One ctest per deployment mode; a gtest skip (no root, no rem_mapper yet) shows as skipped.
add_test(NAME multihost_unicast_peers COMMAND multihost_tests --gtest_filter=Multihost.*)
add_test(NAME discovery_server_two_hosts COMMAND multihost_tests --gtest_filter=DiscoveryServer.*)
# The same stack twice through nr5g_link_emulator: a transparent bridge, then
# 20 ms +- 10 ms and 1 % loss each way (about 40 s of the TIMEOUT).
add_test(NAME multihost_impaired_link COMMAND multihost_tests --gtest_filter=MultihostImpairedLink.*)
set_tests_properties(multihost_unicast_peers discovery_server_two_hosts multihost_impaired_link PROPERTIES
  TIMEOUT 150 PROCESSORS 2 RUN_SERIAL TRUE SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" LABELS "dds;netns")
