# The native launcher behind `./nr5g up deploy/stacks/<name>.yaml`.
add_executable(nr5g_launch launcher/main.cpp launcher/stack.cpp)
target_include_directories(nr5g_launch PRIVATE launcher)
target_link_libraries(nr5g_launch PRIVATE nr5g::common CLI11::CLI11 nr5g_warnings)
