# nr5g_cyclone_sub: a Cyclone DDS (C API) subscriber for any nr5g topic, with
# the idlc types of the same IDL (idl/: nr5g_msgs_cyclone). docs/cyclone.md.
add_executable(nr5g_cyclone_sub nr5g_cyclone_sub.c)
set_target_properties(nr5g_cyclone_sub PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(nr5g_cyclone_sub PRIVATE -Wall -Wextra)
target_compile_definitions(nr5g_cyclone_sub PRIVATE NR5G_SOURCE_DIR="${NR5G_SOURCE_DIR}")
target_link_libraries(nr5g_cyclone_sub PRIVATE nr5g_msgs_cyclone)
