# Transport tests: real processes over Cyclone DDS, SHM through one RouDi shared by a fixture.
add_executable(hdrive-transport-probe probe.cpp)
hdrive_warnings(hdrive-transport-probe)
target_link_libraries(hdrive-transport-probe PRIVATE hdrive_transport)
set_target_properties(hdrive-transport-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
