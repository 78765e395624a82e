add_subdirectory(core)
add_executable(evaluator main.cpp)
target_link_libraries(evaluator PRIVATE nr5g::evaluator_core nr5g::dds nr5g_warnings)
