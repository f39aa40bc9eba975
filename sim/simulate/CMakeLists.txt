# hdrive_sim: the whole closed loop in one process (`hdrive simulate`), its log and summary.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_sim ${sim_sources})
target_include_directories(hdrive_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_sim PUBLIC hdrive_nodes hdrive_twin hdrive_log hdrive_signals)
hdrive_warnings(hdrive_sim)
