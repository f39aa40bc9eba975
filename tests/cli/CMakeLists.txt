hdrive_gtest(test_arg_parser SOURCES test_arg_parser.cpp LIBS hdrive_cli LABELS cli)
