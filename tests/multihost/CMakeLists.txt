# Deployment across hosts: hosts:/placement validation, sd_notify readiness and watchdog, and
# three network namespaces running the graph (needs root for ip netns; CI runs as root).
hdrive_gtest(test_multihost SOURCES test_deployment_hosts.cpp test_sd_notify.cpp LIBS hdrive_service LABELS multihost)
# DeploymentController loads the example controller plugin tests/sim builds.
if(TARGET hdrive_controller_vimfc_example)
  add_dependencies(test_multihost hdrive_controller_vimfc_example)
endif()
find_program(HDRIVE_MH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME multihost.sd_notify
  COMMAND ${HDRIVE_MH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sd_notify_test.py $<TARGET_FILE_DIR:hdrive-servo>
          ${CMAKE_CURRENT_BINARY_DIR}/work-sd-notify 80)
set_tests_properties(multihost.sd_notify PROPERTIES LABELS multihost TIMEOUT 60)
add_test(NAME multihost.three_hosts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/three_hosts.sh $<TARGET_FILE_DIR:hdrive> ${CMAKE_CURRENT_BINARY_DIR}/work-three-hosts 81)
# open: fails about 2 of 3 runs here on the calibrated 5 mm tracking bound (docs/status.md)
set_tests_properties(multihost.three_hosts PROPERTIES LABELS "multihost" TIMEOUT 180 RUN_SERIAL TRUE)
# The same run with every service on Fast DDS, discovered through a Fast DDS Discovery Server on
# the control host (fastdds-tools' fast-discovery-server) instead of peer lists.
add_test(NAME multihost.three_hosts_discovery_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/three_hosts.sh $<TARGET_FILE_DIR:hdrive> ${CMAKE_CURRENT_BINARY_DIR}/work-three-hosts-ds 82 ds)
# Labelled open: it fails here since the real-time changes of issue 11 (docs/status.md).
set_tests_properties(multihost.three_hosts_discovery_server PROPERTIES LABELS "multihost;open" TIMEOUT 180 RUN_SERIAL TRUE)
