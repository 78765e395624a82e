add_subdirectory(core)
add_subdirectory(bench)
add_executable(factor_graph main.cpp)
target_link_libraries(factor_graph PRIVATE nr5g::pipeline nr5g::factor_graph_core nr5g::nav_msg nr5g::radio_msg
  nr5g::dds nr5g_warnings)
