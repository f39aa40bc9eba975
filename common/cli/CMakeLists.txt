# hdrive_cli: the shared command-line parser (every binary's --help and usage errors).
add_library(hdrive_cli src/arg_parser.cpp)
target_include_directories(hdrive_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
hdrive_warnings(hdrive_cli)
