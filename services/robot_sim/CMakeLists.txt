add_subdirectory(core)
add_executable(robot_sim main.cpp)
target_link_libraries(robot_sim PRIVATE nr5g::pipeline nr5g::robot_sim_core nr5g::dds nr5g_warnings)
