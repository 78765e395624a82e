# Conversions between the estimators' plain structs and the wire types, for
# the pose_fusion and factor_graph shells (the cores never see DDS types).
add_library(nr5g_pose_fusion_msg src/convert.cpp)
add_library(nr5g::pose_fusion_msg ALIAS nr5g_pose_fusion_msg)
target_include_directories(nr5g_pose_fusion_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_pose_fusion_msg PUBLIC nr5g::pose_fusion_core nr5g::msgs PRIVATE nr5g_warnings)
