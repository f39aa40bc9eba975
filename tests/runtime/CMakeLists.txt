hdrive_gtest(test_runtime SOURCES test_loop_stats.cpp test_periodic_timer.cpp test_realtime.cpp test_data_dir.cpp test_process.cpp LIBS hdrive_runtime LABELS runtime)
