# nr5g_rem_mapper_core: the paper's BEB without DDS (REM layers, residual
# interpolation, persistence, tiles, RSSI positioning). Design: docs/rem_mapper.md.
add_library(nr5g_rem_mapper_core
  src/rem_config.cpp
  src/radio_map.cpp
  src/persistence.cpp
  src/solvers.cpp
  src/rem_mapper.cpp
  src/exports.cpp
  src/rem_node.cpp)
add_library(nr5g::rem_mapper_core ALIAS nr5g_rem_mapper_core)
target_include_directories(nr5g_rem_mapper_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_rem_mapper_core
  PUBLIC nr5g::common nr5g::radio nr5g::nav Eigen3::Eigen
  PRIVATE nr5g_warnings)
