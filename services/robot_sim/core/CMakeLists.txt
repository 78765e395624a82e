# robot_sim core: the world without DDS (trajectory, terrain, IMU and wheel
# odometry models, CSV export/replay). Used by the robot_sim shell and the
# batch runner. Design: docs/robot_sim.md.
add_library(nr5g_robot_sim_core
  src/config.cpp
  src/csv_log.cpp
  src/imu_model.cpp
  src/planar_path.cpp
  src/sim_source.cpp
  src/speed_profile.cpp
  src/terrain.cpp
  src/trajectory.cpp
  src/wheel_odom_model.cpp)
add_library(nr5g::robot_sim_core ALIAS nr5g_robot_sim_core)
target_include_directories(nr5g_robot_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_robot_sim_core
  PUBLIC nr5g::common nr5g::nav
  PRIVATE nr5g_warnings)
