# hdrive_log: the run log (one SQLite file per run), its reader and its CSV/MAT export.
# File I/O lives here and only here; nothing in it is linked into the math targets.
file(GLOB log_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_log ${log_sources})
target_include_directories(hdrive_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hdrive_log PUBLIC hdrive_signals SQLite::SQLite3 Threads::Threads PRIVATE PkgConfig::MATIO ZLIB::ZLIB)
hdrive_warnings(hdrive_log)
