add_subdirectory(core)
add_executable(evaluator main.cpp)
target_link_libraries(evaluator PRIVATE nr5g::pipeline nr5g::evaluator_core nr5g::dds nr5g_warnings)
add_executable(nr5g_report report_main.cpp)
target_link_libraries(nr5g_report PRIVATE nr5g::evaluator_core nr5g_warnings)
# The Monte Carlo figures of ./nr5g eval's drops (monte_carlo.hpp).
add_executable(nr5g_mc_report mc_report_main.cpp)
target_link_libraries(nr5g_mc_report PRIVATE nr5g::evaluator_core CLI11::CLI11 nr5g_warnings)
# The PCRB of a run and what each error of the world costs it (pcrb.hpp).
add_executable(nr5g_pcrb pcrb_main.cpp)
target_link_libraries(nr5g_pcrb PRIVATE nr5g::pipeline nr5g::evaluator_core CLI11::CLI11 nr5g_warnings)
