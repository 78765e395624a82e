# Unit tests per core library, then multi-process DDS tests.
add_subdirectory(common)
foreach(dir robot_sim radio dds)
  if(NOT dir IN_LIST NR5G_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
