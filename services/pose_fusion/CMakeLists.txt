add_subdirectory(core)
add_subdirectory(bench)
add_executable(pose_fusion main.cpp)
target_link_libraries(pose_fusion PRIVATE nr5g::pipeline nr5g::pose_fusion_core nr5g::nav_msg nr5g::dds nr5g_warnings)
