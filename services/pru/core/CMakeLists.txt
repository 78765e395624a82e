# nr5g_pru_core: DDS-free positioning reference unit (3GPP Rel-18 PRU):
# per-gNB differential corrections from a receiver at a surveyed point
# (docs/radio.md, "The PRU"). It measures with the ue_receiver core.
add_library(nr5g_pru_core
  src/pru_config.cpp
  src/pru_corrector.cpp
  src/pru_node.cpp)
add_library(nr5g::pru_core ALIAS nr5g_pru_core)
target_include_directories(nr5g_pru_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_pru_core
  PUBLIC nr5g::ue_receiver_core nr5g::radio nr5g::common
  PRIVATE nr5g_warnings)
