# hdrive_params: the only place that reads parameter YAML (plant/model parameters, sim/params/*.yaml).
file(GLOB params_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_params ${params_sources})
target_include_directories(hdrive_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_params PUBLIC hdrive_model hdrive_twin yaml-cpp)
hdrive_warnings(hdrive_params)
