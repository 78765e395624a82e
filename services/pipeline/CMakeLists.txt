# nr5g_pipeline: the scenario parsed once into every stage's typed
# configuration (RunConfig), for the DDS shells and the batch runner alike.
add_library(nr5g_pipeline src/run_config.cpp src/key_reference.cpp)
add_library(nr5g::pipeline ALIAS nr5g_pipeline)
target_include_directories(nr5g_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_pipeline
  PUBLIC nr5g::common nr5g::nav nr5g::radio nr5g::robot_sim_core nr5g::gnb_emulator_core nr5g::ue_receiver_core nr5g::pru_core
         nr5g::factor_graph_core nr5g::rem_mapper_core nr5g::evaluator_core
  PRIVATE nr5g_warnings)

add_executable(nr5g_config_keys config_keys_main.cpp)
target_link_libraries(nr5g_config_keys PRIVATE nr5g::pipeline CLI11::CLI11 nr5g_warnings)
