hdrive_gtest(hdrive_sim_tests
  SOURCES test_closed_loop.cpp test_run_log.cpp test_chained_closed_loop.cpp test_study.cpp test_twin_closed_loop.cpp
          test_recommendations.cpp test_controller_plugin.cpp
  LIBS hdrive_sim hdrive_params
  LABELS sim)
target_include_directories(hdrive_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nodes)
# scripts/recommendations on short runs: its table comes from the logs (docs/recommendations.md).
find_program(HDRIVE_SYSTEM_PYTHON3_SIM python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME sim.recommendations_table
  COMMAND ${HDRIVE_SYSTEM_PYTHON3_SIM} ${CMAKE_CURRENT_SOURCE_DIR}/test_recommendations_table.py
          $<TARGET_FILE:hdrive> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-recommendations)
set_tests_properties(sim.recommendations_table PROPERTIES LABELS sim TIMEOUT 300)

# Controller plugins (docs/controllers.md). The example, a standalone project, is built here where
# the controller loader finds it from bin/ (bin/../lib/hdrive/controllers, as in an installed
# hdrive); the broken fixtures go to a directory of their own that tests name in HDRIVE_CONTROLLER_PATH.
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/controllers/vimfc_example ${CMAKE_CURRENT_BINARY_DIR}/vimfc_example)
hdrive_warnings(hdrive_controller_vimfc_example)
set_target_properties(hdrive_controller_vimfc_example PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/hdrive/controllers)
set(controller_fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/controller_fixtures)
foreach(fixture wrong_abi no_create ideal_lead0)
  add_library(hdrive_controller_${fixture} MODULE controller_fixtures/${fixture}.cpp)
  target_link_libraries(hdrive_controller_${fixture} PRIVATE hdrive_control)
  hdrive_warnings(hdrive_controller_${fixture})
  set_target_properties(hdrive_controller_${fixture} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${controller_fixture_dir}
                        CXX_VISIBILITY_PRESET hidden)
  add_dependencies(hdrive_sim_tests hdrive_controller_${fixture})
endforeach()
add_dependencies(hdrive_sim_tests hdrive_controller_vimfc_example)
target_compile_definitions(hdrive_sim_tests PRIVATE HDRIVE_CONTROLLER_FIXTURES="${controller_fixture_dir}")
