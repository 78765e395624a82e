# Conversions between the kernel's plain structs (common/nav) and the wire
# types, for the pose_fusion, factor_graph and rem_mapper shells (the cores
# never see DDS types).
add_library(nr5g_nav_msg src/convert.cpp)
add_library(nr5g::nav_msg ALIAS nr5g_nav_msg)
target_include_directories(nr5g_nav_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_nav_msg PUBLIC nr5g::nav nr5g::msgs PRIVATE nr5g_warnings)
