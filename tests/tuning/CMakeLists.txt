hdrive_gtest(tuning_tests
  SOURCES test_params.cpp test_mailbox.cpp
  LIBS hdrive_tuning
  LABELS tuning)
