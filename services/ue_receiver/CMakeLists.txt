add_subdirectory(core)
add_subdirectory(bench)
add_executable(ue_receiver main.cpp)
target_link_libraries(ue_receiver PRIVATE nr5g::pipeline nr5g::ue_receiver_core nr5g::radio_msg nr5g::dds nr5g_warnings)
