# Deployment checks: the compose file, the status tool.

# docker-compose validates the file without a Docker engine (`config` only
# parses and resolves; tried with no daemon socket). The broken copy proves
# the check is not vacuous. Skipped (77) when docker-compose is not installed
# (./nr5g setup installs it from deploy/debian-packages.txt).
set(compose_file ${NR5G_SOURCE_DIR}/deploy/docker-compose.yml)
set(broken_file ${CMAKE_CURRENT_BINARY_DIR}/docker-compose.broken.yml)
add_test(NAME compose_config_valid COMMAND sh -c
  "command -v docker-compose >/dev/null || { echo 'docker-compose not installed: ./nr5g setup'; exit 77; }; docker-compose -f '${compose_file}' config -q && echo 'compose file valid'")
add_test(NAME compose_config_rejects_broken_file COMMAND sh -c
  "command -v docker-compose >/dev/null || exit 77; sed 's/ipv4_address:/ipv4_addres:/' '${compose_file}' > '${broken_file}' && ! docker-compose -f '${broken_file}' config -q")
# The DDS-Security override (docs/deploy.md, "DDS-Security") on top of it.
add_test(NAME compose_secure_config_valid COMMAND sh -c
  "command -v docker-compose >/dev/null || exit 77; docker-compose -f '${compose_file}' -f '${NR5G_SOURCE_DIR}/deploy/docker-compose.secure.yml' config | grep -q 'security=/opt/nr5g-sam/security'")
set_tests_properties(compose_config_valid compose_config_rejects_broken_file compose_secure_config_valid PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 60)

add_executable(deploy_status_tests status_test.cpp)
target_link_libraries(deploy_status_tests PRIVATE nr5g_test_support GTest::gtest_main nr5g_warnings)
add_dependencies(deploy_status_tests nr5g_status robot_sim evaluator)
add_test(NAME status_tool_shows_processes COMMAND deploy_status_tests --gtest_filter=StatusTool.Shows*)
add_test(NAME status_tool_flags_unpublished_topics COMMAND deploy_status_tests --gtest_filter=StatusTool.Flags*)
add_test(NAME status_tool_reports_no_answer COMMAND deploy_status_tests --gtest_filter=StatusTool.Says*)
set_tests_properties(status_tool_shows_processes status_tool_flags_unpublished_topics status_tool_reports_no_answer
  PROPERTIES TIMEOUT 60)

# Launcher features of the deployment (files:, enabled:, discovery_server:).
add_executable(deploy_launcher_tests launcher_features_test.cpp ${NR5G_SOURCE_DIR}/deploy/launcher/stack.cpp)
target_include_directories(deploy_launcher_tests PRIVATE ${NR5G_SOURCE_DIR}/deploy/launcher)
target_link_libraries(deploy_launcher_tests PRIVATE nr5g::common nr5g_test_support GTest::gtest_main nr5g_warnings)
add_dependencies(deploy_launcher_tests nr5g_launch)
gtest_discover_tests(deploy_launcher_tests TEST_PREFIX launcher_ PROPERTIES TIMEOUT 60)
