# hdrive_runtime: loop pacing, loop statistics and real-time process settings shared by services.
file(GLOB runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_runtime ${runtime_sources})
target_include_directories(hdrive_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_runtime PUBLIC Threads::Threads)
hdrive_warnings(hdrive_runtime)
