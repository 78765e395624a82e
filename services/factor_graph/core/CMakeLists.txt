# factor_graph core: the Ceres fixed-lag smoother of the paper's FEB
# (sec. 3.3): SO(3) manifold, IMU preintegration, one factor per file,
# marginalisation, the 200 Hz output path; FixedLagSmoother is a facade over
# the input gate, the start-up initialiser, the keyframe window, the output
# propagator and the history. No DDS. Design: docs/estimation.md.
add_library(nr5g_factor_graph_core
  src/imu_buffer.cpp
  src/imu_factor.cpp
  src/input_gate.cpp
  src/keyframe_history.cpp
  src/keyframe_window.cpp
  src/linear_prior.cpp
  src/marginalizer.cpp
  src/output_propagator.cpp
  src/preintegration.cpp
  src/range_factor.cpp
  src/smoother.cpp
  src/smoother_config.cpp
  src/so3_manifold.cpp
  src/startup_initialiser.cpp
  src/factor_graph_node.cpp)
add_library(nr5g::factor_graph_core ALIAS nr5g_factor_graph_core)
target_include_directories(nr5g_factor_graph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_factor_graph_core
  PUBLIC nr5g::common nr5g::nav nr5g::radio Ceres::ceres
  PRIVATE nr5g_warnings)
