# The native launcher behind `./nr5g up deploy/stacks/<name>.yaml`.
add_executable(nr5g_launch launcher/main.cpp launcher/stack.cpp)
target_include_directories(nr5g_launch PRIVATE launcher)
target_link_libraries(nr5g_launch PRIVATE nr5g::common CLI11::CLI11 nr5g_warnings)

# `./nr5g status`: one table of every process's nr5g/status.
add_executable(nr5g_status status/main.cpp)
target_link_libraries(nr5g_status PRIVATE nr5g::dds CLI11::CLI11 nr5g_warnings)

# A Cyclone DDS subscriber for the same wire contract (docs/cyclone.md).
add_subdirectory(cyclone)

# The DDS-Security documents from the access table (`./nr5g security init`).
add_executable(nr5g_security_xml security/xml.cpp)
target_link_libraries(nr5g_security_xml PRIVATE nr5g::dds CLI11::CLI11 nr5g_warnings)
