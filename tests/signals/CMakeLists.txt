hdrive_gtest(test_signals SOURCES test_messages_match_idl.cpp test_all_finite.cpp test_event_codes.cpp test_enum_names.cpp test_valid_enums.cpp LIBS hdrive_signals LABELS signals)
# The topic-table generator (idl/generate_message_table.py) on the real sources and on broken ones.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME signals.generate_message_table COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_generate_message_table.py)
set_tests_properties(signals.generate_message_table PROPERTIES LABELS signals TIMEOUT 60)
