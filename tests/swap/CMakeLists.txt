# The runtime sim <-> hardware swap and the bridge's interlocks, multi-process on the real
# service binaries (hdrive-sim, -servo, -supervisor, -logger, -bridge), asserted on the run log.
# Domains 60 and 61 (the swap range). The shipped deploy/sim-and-bridge.yaml as it is (iceoryx
# fast path, real-time settings, the bridge's interlock timings), each test on a RouDi of its own.
add_executable(swap_inject swap_inject.cpp)
target_link_libraries(swap_inject PRIVATE hdrive_service)
hdrive_warnings(swap_inject)
find_program(HDRIVE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_domain 60)
foreach(group Swap Interlocks)
  add_test(NAME swap.${group}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/transport/private_roudi.sh ${PROJECT_SOURCE_DIR}/deploy/roudi.toml
            ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_swap.py $<TARGET_FILE_DIR:swap_inject>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${_domain} ${group})
  set_tests_properties(swap.${group} PROPERTIES LABELS swap TIMEOUT 180)
  math(EXPR _domain "${_domain} + 1")
endforeach()
