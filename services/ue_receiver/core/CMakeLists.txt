# nr5g_ue_receiver_core: DDS-free PRS ToA estimation and multilateration
# (the paper's UEB, §3.2; design in docs/radio.md).
add_library(nr5g_ue_receiver_core
  src/toa_estimator.cpp
  src/nlos_detector.cpp
  src/genetic_fix.cpp
  src/ue_receiver_config.cpp
  src/ue_receiver.cpp
  src/epoch_assembler.cpp
  src/fix_quality.cpp
  src/receiver_node.cpp
  src/pru_corrections.cpp)
add_library(nr5g::ue_receiver_core ALIAS nr5g_ue_receiver_core)
target_include_directories(nr5g_ue_receiver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_ue_receiver_core
  PUBLIC nr5g::radio nr5g::common nr5g::nav
  PRIVATE nr5g_warnings)
