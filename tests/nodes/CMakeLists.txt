hdrive_gtest(hdrive_nodes_tests
  SOURCES test_supervisor_node.cpp test_servo_node.cpp test_sim_node.cpp test_log_backpressure.cpp test_setpoint_ring.cpp test_command_gate.cpp test_writer_lock.cpp
          test_telemetry_combiner.cpp
  LIBS hdrive_nodes
  LABELS nodes)
