add_library(nr5g_common
  src/config.cpp
  src/log.cpp
  src/time.cpp
  src/progress_gate.cpp
  src/stamp_guard.cpp
  src/shutdown.cpp
  src/scenario.cpp)
add_library(nr5g::common ALIAS nr5g_common)
target_include_directories(nr5g_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_common
  PUBLIC yaml-cpp spdlog::spdlog Eigen3::Eigen Threads::Threads
  PRIVATE nr5g_warnings)
target_compile_definitions(nr5g_common PUBLIC NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}")
