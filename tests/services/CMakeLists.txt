# The service graph as separate processes (issue 4): chapter-4 experiments through hdrive launch,
# lockstep repeatability (also under CPU load) and agreement with hdrive simulate, faults (SIGKILL
# of each service) and bad input in real time. Every assertion reads the logger's SQLite file.
# Domain ids 30..59, one per test; CTest TIMEOUT on each; test_graph.py kills what it started
# (children also die with it: PR_SET_PDEATHSIG). Needs the Debian python3 (sqlite3, yaml).
# As root each test runs in a mount namespace with its own RouDi; otherwise on the fixture's.
add_executable(hdrive-graph-injector injector.cpp)
hdrive_warnings(hdrive-graph-injector)
target_link_libraries(hdrive-graph-injector PRIVATE hdrive_service)
set_target_properties(hdrive-graph-injector PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# The loop runner (service/loop_runner.h) on fakes: pacing order, timeouts, fault edges.
hdrive_gtest(test_loop_runner SOURCES test_loop_runner.cpp LIBS hdrive_service LABELS nodes)
hdrive_gtest(test_graph_wiring SOURCES test_graph_wiring.cpp LIBS hdrive_service LABELS nodes)
# Out-of-range enumeration values at the measured-state intake and the plant-selection gate.
hdrive_gtest(test_hostile_enums SOURCES test_hostile_enums.cpp LIBS hdrive_service LABELS "nodes;memory")
# The parameter protocol's service side over the in-memory backend (the test is client and loop).
hdrive_gtest(test_param_server SOURCES test_param_server.cpp LIBS hdrive_service LABELS "nodes;memory")
# The servo's service loop in-process over the in-memory transport backend (no RouDi, no DDS):
# compiled from the service's own source, so the test runs exactly the loop hdrive-servo runs
# (and compares it with sim::ClosedLoop, hence hdrive_sim).
hdrive_gtest(test_servo_loop_memory SOURCES test_servo_loop_memory.cpp ${PROJECT_SOURCE_DIR}/services/servo/servo_service.cpp
             LIBS hdrive_service hdrive_bridge hdrive_sim LABELS "nodes;memory")
target_include_directories(test_servo_loop_memory PRIVATE ${PROJECT_SOURCE_DIR}/services/servo)
hdrive_gtest(test_supervisor_loop_memory SOURCES test_supervisor_loop_memory.cpp
             ${PROJECT_SOURCE_DIR}/services/supervisor/supervisor_service.cpp LIBS hdrive_service hdrive_sim
             LABELS "nodes;memory")
target_include_directories(test_supervisor_loop_memory PRIVATE ${PROJECT_SOURCE_DIR}/services/supervisor)

find_program(HDRIVE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/test_graph.py)
# name domain timeout [extra label] (label `open`: required, not achieved yet; docs/status.md)
set(_tests
    "periodic_lockstep 30 240"
    "constant_lockstep 31 180"
    "chained_lockstep 45 180"
    "twin_lockstep 46 180"
    "tuning_schedule_lockstep 47 180"
    "controller_plugin_lockstep 55 180"
    "controller_plugin_live 53 300"
    "live_tuning 48 300"
    "repeatable_under_load 32 150"
    "kill_supervisor_and_restart 33 90"
    "kill_servo 34 90"
    "kill_sim 35 90"
    "kill_logger 36 90 open"
    "bad_setpoints 37 90"
    "bad_commands_and_config 38 90"
    "intruder_commands 41 120"
    "impostor_inputs 42 150"
    "hostile_enums 59 150"
    "hostile_parameters 54 120"
    "logger_disk_full 43 120"
    "roudi_killed 44 150"
    "roudi_stuck 51 150"
    "secured_graph 50 180 security"
    "lockstep_waits_for_logger 40 150"
    "realtime_2min_no_gaps 39 300 long open")
foreach(t ${_tests})
  separate_arguments(t)
  list(GET t 0 name)
  list(GET t 1 domain)
  list(GET t 2 timeout)
  set(labels graph)
  list(LENGTH t n)
  if(n GREATER 3)
    list(SUBLIST t 3 -1 extra)
    list(APPEND labels ${extra})
  endif()
  # Each test on a RouDi of its own: a SIGKILL can wedge RouDi (tests/transport/private_roudi.sh).
  add_test(NAME services.${name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/transport/private_roudi.sh ${PROJECT_SOURCE_DIR}/deploy/roudi.toml
                   ${HDRIVE_SYSTEM_PYTHON3} ${_script} --bin $<TARGET_FILE_DIR:hdrive>
                   --injector $<TARGET_FILE:hdrive-graph-injector>
                   --intruder $<TARGET_FILE:hdrive-interop-cyclone-intruder>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work-${name} --domain ${domain} ${name})
  set_tests_properties(services.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout} FIXTURES_REQUIRED roudi)
  if(name MATCHES "^roudi_")  # hdrive launch starts (and the test kills or stops) its own RouDi
    set_tests_properties(services.${name} PROPERTIES ENVIRONMENT HDRIVE_PRIVATE_ROUDI_NONE=1 SKIP_RETURN_CODE 77)
  endif()
  # Real-time runs alone (lockstep results do not depend on load, so those may overlap).
  if(NOT name MATCHES "lockstep|repeatable")
    set_tests_properties(services.${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()

# Issue 14: hdrive log play, recorded again by the logger (DDS over UDP, no RouDi needed).
add_test(NAME services.log_play
         COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_log_play.py $<TARGET_FILE_DIR:hdrive>
                 ${CMAKE_CURRENT_BINARY_DIR}/work-log_play 49)
set_tests_properties(services.log_play PROPERTIES LABELS graph TIMEOUT 180)

# Issue 14: hdrive dashboard in Debian's Chromium (headless, puppeteer-core from tests/js) against
# a realtime graph over UDP; commands checked in the run log.
find_program(HDRIVE_NODE node)
add_test(NAME services.dashboard
         COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_dashboard.py $<TARGET_FILE_DIR:hdrive> ${HDRIVE_NODE}
                 ${PROJECT_SOURCE_DIR}/tests/js/dashboard_browser.mjs ${CMAKE_CURRENT_BINARY_DIR}/work-dashboard 57)
set_tests_properties(services.dashboard PROPERTIES LABELS graph TIMEOUT 720 RUN_SERIAL TRUE)
# Issue 14: the Foxglove WebSocket protocol (@foxglove/ws-protocol from tests/js) and a client that
# stops reading (drops for it alone, no gaps for a normal client); parameter sets in the run log.
add_test(NAME services.foxglove
         COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_foxglove.py $<TARGET_FILE_DIR:hdrive> ${HDRIVE_NODE}
                 ${PROJECT_SOURCE_DIR}/tests/js ${CMAKE_CURRENT_BINARY_DIR}/work-foxglove 52)
set_tests_properties(services.foxglove PROPERTIES LABELS graph TIMEOUT 720 RUN_SERIAL TRUE)
# Issue 14: the dashboard as a service of the graph (services: dashboard:, hdrive launch): a refused
# configuration before anything starts, the page served at the configured port, stopped with the
# graph, and its death not fatal to the graph.
add_test(NAME services.dashboard_service
         COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_dashboard_service.py $<TARGET_FILE_DIR:hdrive>
                 ${CMAKE_CURRENT_BINARY_DIR}/work-dashboard-service 56)
set_tests_properties(services.dashboard_service PROPERTIES LABELS graph TIMEOUT 300 RUN_SERIAL TRUE)
