# hdrive_config: the table-driven configuration reader every YAML reader shares (no middleware):
# one error type naming file, key and line; key tables (key, type, unit, bounds, default, meaning)
# that reject unknown keys with a "did you mean" and print themselves as docs' Markdown tables.
add_library(hdrive_config src/error.cpp src/reader.cpp)
target_include_directories(hdrive_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_config PUBLIC yaml-cpp)
hdrive_warnings(hdrive_config)
