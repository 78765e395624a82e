# Benchmarks (not tests): EKF predict and updates.
add_executable(pose_fusion_bench pose_fusion_bench.cpp)
target_link_libraries(pose_fusion_bench PRIVATE nr5g::nav benchmark::benchmark nr5g_warnings)
