# hdrive_control: control laws, virtual model, servo filters and trajectories. Eigen only: no I/O.
file(GLOB control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_control ${control_sources})
target_include_directories(hdrive_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_control PUBLIC hdrive_model)
hdrive_warnings(hdrive_control)
