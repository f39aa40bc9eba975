# hdrive_controller_loader: the controller loader, which finds a controller plugin by name and
# loads it (dlopen). Used when a node is built, never in the per-sample path.
add_library(hdrive_controller_loader src/controller_loader.cpp)
target_include_directories(hdrive_controller_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_controller_loader PUBLIC hdrive_control PRIVATE hdrive_runtime ${CMAKE_DL_LIBS})
hdrive_warnings(hdrive_controller_loader)
add_library(hdrive::controller_loader ALIAS hdrive_controller_loader)
