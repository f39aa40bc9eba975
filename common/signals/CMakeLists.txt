# hdrive_signals: middleware-free message structs mirroring idl/hdrive.idl, their field lists and
# the event codes. Header-only; nothing of the log (the log's rows of them: hdrive/log/log_rows.h).
add_library(hdrive_signals INTERFACE)
target_include_directories(hdrive_signals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
