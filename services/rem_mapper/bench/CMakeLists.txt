# Benchmarks (not tests): RSSI solve GA vs default, map update, tile encode, save.
add_executable(rem_mapper_bench rem_mapper_bench.cpp)
target_link_libraries(rem_mapper_bench PRIVATE nr5g::rem_mapper_core benchmark::benchmark nr5g_warnings)
