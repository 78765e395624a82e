# Unit tests per core library, then multi-process DDS tests.
add_subdirectory(support)
add_subdirectory(common)
foreach(dir nav robot_sim radio evaluator launcher dds estimation rem_mapper multihost cyclone deploy e2e faults)
  if(NOT dir IN_LIST NR5G_SKIP_DIRS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
