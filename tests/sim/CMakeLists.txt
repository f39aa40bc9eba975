hdrive_gtest(hdrive_sim_tests
  SOURCES test_closed_loop.cpp test_run_log.cpp test_chained_closed_loop.cpp test_study.cpp test_twin_closed_loop.cpp
          test_recommendations.cpp
  LIBS hdrive_sim hdrive_params
  LABELS sim)
target_include_directories(hdrive_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nodes)
