add_executable(hdrive-sim main.cpp sim_service.cpp)
target_link_libraries(hdrive-sim PRIVATE hdrive_service)
hdrive_warnings(hdrive-sim)
