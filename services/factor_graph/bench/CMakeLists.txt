# Benchmarks (not tests): keyframe update vs window size, the 200 Hz output path.
add_executable(factor_graph_bench factor_graph_bench.cpp)
target_include_directories(factor_graph_bench PRIVATE ${NR5G_SOURCE_DIR}/tests/support)  # synthetic.hpp
target_link_libraries(factor_graph_bench PRIVATE nr5g::factor_graph_core nr5g::robot_sim_core
  benchmark::benchmark nr5g_warnings)
