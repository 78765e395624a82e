# rem_mapper: the paper's BEB. core/ is the DDS-free library (REM layers,
# interpolation, persistence, RSSI positioning); main.cpp the DDS shell.
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/CMakeLists.txt)
  return()
endif()
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(rem_mapper main.cpp)
  target_link_libraries(rem_mapper PRIVATE nr5g::pipeline nr5g::rem_mapper_core nr5g::nav_msg nr5g::radio_msg
    nr5g::dds nr5g_warnings)
endif()
