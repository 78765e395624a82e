# nr5g_gnb_emulator_core: DDS-free PRS/RSSI emulation (signal model: docs/radio.md).
add_library(nr5g_gnb_emulator_core
  src/channel_config.cpp
  src/shadow_field.cpp
  src/timing_errors.cpp
  src/los_model.cpp
  src/tdl.cpp
  src/gnb_emulator.cpp
  src/epoch_scheduler.cpp
  src/bound_writer.cpp
  src/gnb_node.cpp)
add_library(nr5g::gnb_emulator_core ALIAS nr5g_gnb_emulator_core)
target_include_directories(nr5g_gnb_emulator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Boost.Random (header-only): the ziggurat normal for the per-RE noise.
find_package(Boost 1.70 REQUIRED)
# robot_sim core (PRIVATE): the world's barn, read where robot_sim reads it.
target_link_libraries(nr5g_gnb_emulator_core PUBLIC nr5g::radio nr5g::common
  PRIVATE nr5g::robot_sim_core Boost::headers nr5g_warnings)

# gnb_emulator_bench: time per PRS epoch, shipped scenarios and the TR 38.901
# test overlays (not a test; figures in docs/radio.md).
add_executable(gnb_emulator_bench bench/gnb_emulator_bench.cpp)
target_link_libraries(gnb_emulator_bench PRIVATE nr5g::gnb_emulator_core benchmark::benchmark nr5g_warnings)
target_compile_definitions(gnb_emulator_bench PRIVATE
  NR5G_GNB_EMULATOR_TEST_DIR="${NR5G_SOURCE_DIR}/tests/gnb_emulator")
