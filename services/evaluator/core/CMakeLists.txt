find_package(nlohmann_json 3 REQUIRED)
add_library(nr5g_evaluator_core src/tum.cpp src/metrics.cpp src/bound.cpp src/segments.cpp src/stream_stats.cpp
  src/report.cpp src/pcrb.cpp src/health.cpp src/monte_carlo.cpp)
add_library(nr5g::evaluator_core ALIAS nr5g_evaluator_core)
target_include_directories(nr5g_evaluator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# robot_sim_core: the split of the prior/post segments is the trajectory's (segments.hpp).
# pcrb.cpp: the trajectory (robot_sim), the INS error model (pose_fusion), the
# cells (radio) and the sync-error model (gnb_emulator); all DDS-free cores.
target_link_libraries(nr5g_evaluator_core PUBLIC nr5g::common nr5g::robot_sim_core PRIVATE
  nr5g::nav nlohmann_json::nlohmann_json nr5g_warnings)
