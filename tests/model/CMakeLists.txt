hdrive_gtest(model_tests
  SOURCES test_rk4.cpp test_tilt4.cpp test_tilt4_coordinates.cpp test_plant.cpp
          test_linearisation.cpp test_link_dynamics.cpp test_rigid3_solve.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS hdrive_model
  LABELS model)
