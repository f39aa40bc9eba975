hdrive_gtest(log_tests
  SOURCES test_table_spec.cpp test_log_writer.cpp test_row_ring.cpp test_async_log_writer.cpp
          test_export.cpp
  LIBS hdrive_log SQLite::SQLite3 PkgConfig::MATIO
  LABELS log)
# Separate binary: it replaces the global operator new to count allocations.
hdrive_gtest(log_push_allocation_tests
  SOURCES test_push_allocation.cpp
  LIBS hdrive_log
  LABELS log)
