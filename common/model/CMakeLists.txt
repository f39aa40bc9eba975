# hdrive_model: plant models, integrator, coordinates and analyses. Eigen only: no I/O.
file(GLOB model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_model ${model_sources})
target_include_directories(hdrive_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hdrive_model PUBLIC Eigen3::Eigen)
hdrive_warnings(hdrive_model)
