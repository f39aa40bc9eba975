# hdrive_signals: middleware-free message structs mirroring idl/hdrive.idl, their field lists,
# and their log rows. Header-only.
add_library(hdrive_signals INTERFACE)
target_include_directories(hdrive_signals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_signals INTERFACE hdrive_log)
