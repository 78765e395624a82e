# Unit tests per core library, then multi-process DDS tests.
add_subdirectory(common)
add_subdirectory(robot_sim)
