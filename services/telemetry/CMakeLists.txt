add_executable(hdrive-telemetry main.cpp telemetry_service.cpp)
target_link_libraries(hdrive-telemetry PRIVATE hdrive_service hdrive_nodes)
hdrive_warnings(hdrive-telemetry)
