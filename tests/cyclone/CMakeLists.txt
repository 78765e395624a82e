# Fast DDS services -> Cyclone DDS tool (deploy/cyclone) over UDP on loopback.
add_executable(cyclone_tests cyclone_test.cpp)
target_link_libraries(cyclone_tests PRIVATE nr5g_test_netns nr5g_test_support GTest::gtest_main nr5g_warnings)
target_compile_definitions(cyclone_tests PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}")
add_dependencies(cyclone_tests nr5g_cyclone_sub nr5g_launch robot_sim gnb_emulator ue_receiver pose_fusion
  factor_graph evaluator)
if(TARGET rem_mapper)
  add_dependencies(cyclone_tests rem_mapper)
endif()
add_test(NAME cyclone_receives_localization COMMAND cyclone_tests --gtest_filter=Cyclone.ReceivesLocalization*)
add_test(NAME cyclone_receives_radio_map COMMAND cyclone_tests --gtest_filter=Cyclone.ReceivesLatchedRadioMap*)
add_test(NAME cyclone_rejects_unknown_topic COMMAND cyclone_tests --gtest_filter=Cyclone.RejectsUnknownTopic)
set_tests_properties(cyclone_receives_localization cyclone_receives_radio_map PROPERTIES
  TIMEOUT 150 PROCESSORS 2 RUN_SERIAL TRUE SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
