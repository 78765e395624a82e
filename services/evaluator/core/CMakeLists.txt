add_library(nr5g_evaluator_core src/tum.cpp src/metrics.cpp)
add_library(nr5g::evaluator_core ALIAS nr5g_evaluator_core)
target_include_directories(nr5g_evaluator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_evaluator_core PUBLIC nr5g::common PRIVATE nr5g_warnings)
