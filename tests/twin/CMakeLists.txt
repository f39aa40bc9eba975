hdrive_gtest(twin_tests
  SOURCES test_axis_friction.cpp test_lugre_friction.cpp test_cogging.cpp test_link_gravity.cpp
          test_flexible_modes.cpp test_encoder_sensor.cpp test_amplifier.cpp test_twin_plant.cpp test_welch.cpp
          ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS hdrive_twin
  LABELS model twin)
