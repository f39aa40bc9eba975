add_executable(hdrive-servo main.cpp servo_service.cpp)
target_link_libraries(hdrive-servo PRIVATE hdrive_service hdrive_bridge)
hdrive_warnings(hdrive-servo)
