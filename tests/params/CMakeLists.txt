hdrive_gtest(params_tests
  SOURCES test_plant_params.cpp
  LIBS hdrive_params
  LABELS params)
