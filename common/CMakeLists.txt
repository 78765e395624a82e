# common/: only what several processes truly share.
#   core/ - config, logging, time, geometry: no DDS include (nr5g_common)
#   dds/  - the typed Fast DDS layer (nr5g_dds)
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(radio)
add_subdirectory(radio_msg)
