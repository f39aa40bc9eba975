# The hdrive tool end to end, one CTest test per group. Needs the Debian interpreter
# (numpy, scipy, matplotlib); a pyenv python3 earlier on PATH may lack them.
find_program(HDRIVE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(group Controllability TrackingDynamics SimulateAndLog Spectrum BadInput Help)
  add_test(NAME tools.${group}
    COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_hdrive_tool.py
            $<TARGET_FILE:hdrive> ${CMAKE_CURRENT_BINARY_DIR}/work-${group} ${group})
  set_tests_properties(tools.${group} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()
# Every module the project's Python imports (and the shell scripts' commands) comes from a Debian
# package scripts/setup installs: offline, from the dpkg database.
add_test(NAME tools.SetupPackages
  COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_setup_packages.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.SetupPackages PROPERTIES LABELS tools TIMEOUT 60)
# docs/parameters.md is generated from the parameter tables (hdrive param doc): the committed page
# must equal what the code declares.
add_test(NAME tools.parameters_doc
  COMMAND sh -c "\"$1\" param doc | diff -u \"$2\" -" sh $<TARGET_FILE:hdrive> ${PROJECT_SOURCE_DIR}/docs/parameters.md)
set_tests_properties(tools.parameters_doc PROPERTIES LABELS tools TIMEOUT 30)
# docs/events.md likewise from the event code table (hdrive events --doc).
add_test(NAME tools.events_doc
  COMMAND sh -c "\"$1\" events --doc | diff -u \"$2\" -" sh $<TARGET_FILE:hdrive> ${PROJECT_SOURCE_DIR}/docs/events.md)
set_tests_properties(tools.events_doc PROPERTIES LABELS tools TIMEOUT 30)
