# batch_runner: the same cores in one process, no DDS, deterministic.
add_executable(batch_runner main.cpp)
target_link_libraries(batch_runner PRIVATE nr5g::pipeline nr5g::robot_sim_core nr5g::gnb_emulator_core nr5g::ue_receiver_core
  nr5g::nav nr5g::pose_fusion_core nr5g::factor_graph_core nr5g::rem_mapper_core nr5g::evaluator_core CLI11::CLI11 nr5g_warnings)
