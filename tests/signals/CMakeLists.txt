hdrive_gtest(test_signals SOURCES test_messages_match_idl.cpp test_log_rows.cpp test_all_finite.cpp test_event_codes.cpp LIBS hdrive_signals LABELS signals)
