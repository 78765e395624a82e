# pose_fusion core: the error-state EKF (the paper's robot_localization role)
# and the estimation pieces shared with factor_graph (SO(3), IMU noise and
# propagation, measurement structs, counters). No DDS. Design: docs/estimation.md.
add_library(nr5g_pose_fusion_core
  src/chi2.cpp
  src/counters.cpp
  src/ekf.cpp
  src/ekf_config.cpp
  src/imu_noise.cpp
  src/measurement_models.cpp
  src/nav_state.cpp
  src/replay_ekf.cpp)
add_library(nr5g::pose_fusion_core ALIAS nr5g_pose_fusion_core)
target_include_directories(nr5g_pose_fusion_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# robot_sim_core for the sample structs (ImuSample, OdomSample) only.
target_link_libraries(nr5g_pose_fusion_core
  PUBLIC nr5g::common nr5g::robot_sim_core Eigen3::Eigen
  PRIVATE nr5g_warnings)
