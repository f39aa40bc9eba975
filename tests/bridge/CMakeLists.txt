hdrive_gtest(bridge_tests
  SOURCES test_calibration.cpp test_velocity_estimator.cpp test_bridge_config.cpp test_comedi_device.cpp
          test_emulated_bridge.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS hdrive_bridge
  LABELS bridge)
