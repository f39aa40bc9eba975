hdrive_gtest(config_tests SOURCES test_config_reader.cpp LIBS hdrive_config LABELS config)
