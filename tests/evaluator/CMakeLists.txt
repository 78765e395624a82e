find_package(nlohmann_json 3 REQUIRED)
add_executable(evaluator_core_tests tum_test.cpp metrics_test.cpp report_test.cpp stream_stats_test.cpp plots_test.cpp
  pcrb_test.cpp health_test.cpp monte_carlo_test.cpp)
target_link_libraries(evaluator_core_tests PRIVATE nr5g::evaluator_core nr5g::robot_sim_core nlohmann_json::nlohmann_json GTest::gtest_main
  nr5g_warnings)
# The command-line tests run the real nr5g_report and the plot script.
add_dependencies(evaluator_core_tests nr5g_report nr5g_mc_report)
target_compile_definitions(evaluator_core_tests PRIVATE NR5G_REPORT_BIN="$<TARGET_FILE:nr5g_report>"
  NR5G_MC_REPORT_BIN="$<TARGET_FILE:nr5g_mc_report>"
  NR5G_PLOTS_PY="${NR5G_SOURCE_DIR}/services/evaluator/plots/nr5g_plots.py")
gtest_discover_tests(evaluator_core_tests)
