# nr5g_pose_fusion_core: the UEB's EKF node (output and health policy) on the
# kernel's ReplayEkf. No DDS.
add_library(nr5g_pose_fusion_core src/pose_fusion_node.cpp)
add_library(nr5g::pose_fusion_core ALIAS nr5g_pose_fusion_core)
target_include_directories(nr5g_pose_fusion_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_pose_fusion_core PUBLIC nr5g::nav PRIVATE nr5g_warnings)
