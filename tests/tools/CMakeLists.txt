# The hdrive tool end to end, one CTest test per group. Needs the Debian interpreter
# (numpy, scipy, matplotlib); a pyenv python3 earlier on PATH may lack them.
find_program(HDRIVE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(group Controllability TrackingDynamics SimulateAndLog BadInput Help)
  add_test(NAME tools.${group}
    COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_hdrive_tool.py
            $<TARGET_FILE:hdrive> ${CMAKE_CURRENT_BINARY_DIR}/work-${group} ${group})
  set_tests_properties(tools.${group} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()
