# hdrive_tuning: the live parameter model (issue 13): one declaration table per service, the
# validation every write goes through (configuration, schedule, wire) and the lock-free mailbox
# that hands a prepared set to a loop thread. No middleware, no I/O.
file(GLOB tuning_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_tuning ${tuning_sources})
target_include_directories(hdrive_tuning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_tuning PUBLIC hdrive_control)
hdrive_warnings(hdrive_tuning)
