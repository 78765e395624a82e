# RunConfig and the key reference, the radio sections read across the cores
# that parse them (radio_config_test.cpp), and the nodes wired as the shells
# and batch_runner drive them (nodes_test.cpp), the knowledge boundary: no
# consumer reads the emulator's truth (knowledge_boundary_test.cpp).
add_executable(pipeline_tests run_config_test.cpp radio_config_test.cpp nodes_test.cpp knowledge_boundary_test.cpp)
target_link_libraries(pipeline_tests PRIVATE nr5g::pipeline nr5g::pose_fusion_core nr5g_test_support
  GTest::gtest_main nr5g_warnings)
target_compile_definitions(pipeline_tests PRIVATE NR5G_SCENARIO_DIR="${NR5G_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
