# hdrive_twin: the digital twin's effects (friction, cogging, gravity, flexible modes, sensors,
# amplifiers) around the rigid-body plants, and the Welch spectrum. Eigen and hdrive_model only.
file(GLOB twin_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_twin ${twin_sources})
target_include_directories(hdrive_twin PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hdrive_twin PUBLIC hdrive_model)
hdrive_warnings(hdrive_twin)
