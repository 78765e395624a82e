add_subdirectory(core)
add_executable(gnb_emulator main.cpp)
target_link_libraries(gnb_emulator PRIVATE nr5g::pipeline nr5g::gnb_emulator_core nr5g::radio_msg nr5g::dds nr5g_warnings)
