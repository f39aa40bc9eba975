hdrive_gtest(log_tests
  SOURCES test_table_spec.cpp test_log_writer.cpp test_row_ring.cpp test_async_log_writer.cpp
          test_export.cpp test_storage_failure.cpp test_log_rows.cpp
  LIBS hdrive_log hdrive_runtime SQLite::SQLite3 PkgConfig::MATIO
  LABELS log)
hdrive_gtest(log_quality_tests SOURCES test_run_quality.cpp LIBS hdrive_log hdrive_signals LABELS log)
# Separate binary: it replaces the global operator new to count allocations.
hdrive_gtest(log_push_allocation_tests
  SOURCES test_push_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS hdrive_log
  LABELS log)

# plot_run.py needs the Debian interpreter (python3-matplotlib); a pyenv python3 on PATH may lack it.
add_executable(make_plot_fixture make_plot_fixture.cpp)
hdrive_warnings(make_plot_fixture)
target_link_libraries(make_plot_fixture PRIVATE hdrive_log)
set_target_properties(make_plot_fixture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
find_program(HDRIVE_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME log.plot_run
  COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_run.py
          ${CMAKE_CURRENT_SOURCE_DIR}/../../scripts/plot_run.py
          $<TARGET_FILE:make_plot_fixture> ${CMAKE_CURRENT_BINARY_DIR}/plot_run)
set_tests_properties(log.plot_run PROPERTIES LABELS log)

# The log on a full disk (issue 12): the probe fills a 512 KiB tmpfs in a private mount namespace.
add_executable(disk_full_probe disk_full_probe.cpp)
hdrive_warnings(disk_full_probe)
target_link_libraries(disk_full_probe PRIVATE hdrive_log)
set_target_properties(disk_full_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME log.disk_full
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.sh $<TARGET_FILE:disk_full_probe> ${HDRIVE_SYSTEM_PYTHON3}
          ${CMAKE_CURRENT_SOURCE_DIR}/check_disk_full.py ${CMAKE_CURRENT_BINARY_DIR}/disk_full)
set_tests_properties(log.disk_full PROPERTIES LABELS log SKIP_RETURN_CODE 77 TIMEOUT 120)

# MCAP export read back by @mcap/core (tests/js, installed by scripts/setup with npm ci).
add_executable(make_mcap_fixture make_mcap_fixture.cpp)
hdrive_warnings(make_mcap_fixture)
target_link_libraries(make_mcap_fixture PRIVATE hdrive_log hdrive_signals)
set_target_properties(make_mcap_fixture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
find_program(HDRIVE_NODE node)
add_test(NAME log.mcap_export
  COMMAND ${HDRIVE_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_mcap_export.py $<TARGET_FILE:hdrive>
          $<TARGET_FILE:make_mcap_fixture> ${HDRIVE_NODE} ${PROJECT_SOURCE_DIR}/tests/js/mcap_read.mjs
          ${CMAKE_CURRENT_BINARY_DIR}/mcap_export)
set_tests_properties(log.mcap_export PROPERTIES LABELS log TIMEOUT 180)
