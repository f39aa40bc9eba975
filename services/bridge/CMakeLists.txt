add_executable(hdrive-bridge main.cpp bridge_service.cpp)
target_link_libraries(hdrive-bridge PRIVATE hdrive_service hdrive_bridge hdrive_nodes)
hdrive_warnings(hdrive-bridge)
