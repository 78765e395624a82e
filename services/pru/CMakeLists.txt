add_subdirectory(core)
add_executable(pru main.cpp)
target_link_libraries(pru PRIVATE nr5g::pipeline nr5g::pru_core nr5g::radio_msg nr5g::dds nr5g_warnings)
