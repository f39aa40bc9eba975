add_executable(hdrive-logger main.cpp logger_service.cpp)
target_link_libraries(hdrive-logger PRIVATE hdrive_service)
hdrive_warnings(hdrive-logger)
