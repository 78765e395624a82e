add_library(nr5g_test_support STATIC process.cpp)
target_include_directories(nr5g_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nr5g_test_support PUBLIC NR5G_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(nr5g_test_support PRIVATE nr5g_warnings)

# Network namespaces (root) for the multi-host and Cyclone tests; a library
# of its own so that the unit-test targets do not build it.
add_library(nr5g_test_netns STATIC netns.cpp)
target_link_libraries(nr5g_test_netns PUBLIC nr5g_test_support PRIVATE nr5g_warnings)
