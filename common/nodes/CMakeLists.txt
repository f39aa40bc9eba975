# hdrive_nodes: the per-process logic of the plant source, servo and supervisor, with no
# middleware: the services wrap it with DDS, `hdrive simulate` calls it in one process. Also the
# closed loop's configuration both derive the nodes' configurations and the plant from
# (simulation_config.h; the plant's twin effects: hdrive_twin).
file(GLOB nodes_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_nodes ${nodes_sources})
target_include_directories(hdrive_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_nodes PUBLIC hdrive_control hdrive_controller_loader hdrive_model hdrive_signals hdrive_tuning
                      hdrive_twin)
hdrive_warnings(hdrive_nodes)
