# The estimation kernel (nr5g_nav, namespace nr5g::nav): what every
# estimator shares, with no simulator, DDS or service behind it - the sensor
# sample and measurement types, SO(3), the navigation state and IMU
# propagation, IMU noise, chi^2, input validation and counters, the one
# multilateration (Ceres least squares), and the INS EKF with its
# late-input replay (pose_fusion runs it; factor_graph starts up with it;
# rem_mapper's paper tracker is one). Design: docs/estimation.md.
add_library(nr5g_nav
  src/chi2.cpp
  src/counters.cpp
  src/ekf.cpp
  src/ekf_config.cpp
  src/imu_noise.cpp
  src/measurement_models.cpp
  src/multilateration.cpp
  src/nlos_weighting.cpp
  src/nav_state.cpp
  src/replay_ekf.cpp
  src/validate.cpp)
add_library(nr5g::nav ALIAS nr5g_nav)
target_include_directories(nr5g_nav PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_nav PUBLIC nr5g::common Eigen3::Eigen PRIVATE Ceres::ceres nr5g_warnings)
