hdrive_gtest(config_tests SOURCES test_config_reader.cpp LIBS hdrive_config LABELS config)
# ConfigSection (the deployment file's sections) reports through the same error type.
hdrive_gtest(config_section_tests SOURCES test_config_section.cpp LIBS hdrive_service LABELS config)
