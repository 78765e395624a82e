# One folder per process: core/ is its DDS-free library, main.cpp its thin DDS shell.
add_subdirectory(robot_sim)
