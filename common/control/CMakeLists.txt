# hdrive_control: control laws, virtual model, servo filters, trajectories and the axis
# compensation. Eigen only: no I/O.
file(GLOB control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_control ${control_sources})
target_include_directories(hdrive_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# hdrive_twin for the friction and cogging models the compensation shares with the twin (headers).
target_link_libraries(hdrive_control PUBLIC hdrive_model hdrive_twin)
hdrive_warnings(hdrive_control)
add_library(hdrive::control ALIAS hdrive_control)
