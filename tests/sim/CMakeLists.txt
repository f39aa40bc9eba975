hdrive_gtest(hdrive_sim_tests
  SOURCES test_closed_loop.cpp test_run_log.cpp test_chained_closed_loop.cpp test_study.cpp test_twin_closed_loop.cpp
          test_recommendations.cpp
  LIBS hdrive_sim hdrive_params
  LABELS sim)
target_include_directories(hdrive_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nodes)
# scripts/recommendations on short runs: its table comes from the logs (docs/recommendations.md).
find_program(HDRIVE_SYSTEM_PYTHON3_SIM python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME sim.recommendations_table
  COMMAND ${HDRIVE_SYSTEM_PYTHON3_SIM} ${CMAKE_CURRENT_SOURCE_DIR}/test_recommendations_table.py
          $<TARGET_FILE:hdrive> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-recommendations)
set_tests_properties(sim.recommendations_table PROPERTIES LABELS sim TIMEOUT 300)
