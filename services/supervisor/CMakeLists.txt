add_executable(hdrive-supervisor main.cpp supervisor_service.cpp)
target_link_libraries(hdrive-supervisor PRIVATE hdrive_service)
hdrive_warnings(hdrive-supervisor)
