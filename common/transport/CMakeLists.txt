# hdrive_transport: typed publish/subscribe over Cyclone DDS (C API) with iceoryx shared memory.
# Public headers keep Cyclone types out (except messages.h, which includes the generated structs).
add_library(hdrive_transport STATIC
  src/transport_config.cpp
  src/cyclone_config.cpp
  src/roudi.cpp
  src/participant.cpp
  src/cyclone_types.cpp
  src/cyclone_qos.cpp
  src/status.cpp
  src/writer.cpp
  src/reader.cpp)
target_include_directories(hdrive_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_transport PUBLIC hdrive_msg_cyclone PRIVATE CycloneDDS::ddsc yaml-cpp Threads::Threads)
hdrive_warnings(hdrive_transport)
