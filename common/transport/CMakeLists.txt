# hdrive_transport: typed publish/subscribe: fast-path topics over raw iceoryx between local processes,
# everything else (and fast-path samples for readers off this host) over Cyclone DDS (C API) or
# over Fast DDS 2.9 (fastddsgen types, SHM transport, data-sharing loans), chosen per Participant.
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
  src/reader.cpp
  src/fast_participant.cpp
  src/fast_types.cpp
  src/fast_qos.cpp
  src/fast_writer.cpp
  src/fast_reader.cpp
  src/iox_path.cpp
  src/match_monitor.cpp)
target_include_directories(hdrive_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_transport PUBLIC hdrive_msg_cyclone PRIVATE hdrive_msg_fastdds fastrtps CycloneDDS::ddsc iceoryx_posh::iceoryx_posh yaml-cpp Threads::Threads)
# The X-macro field lists of hdrive/signals/messages.h drive the Fast DDS converters (header only;
# no link to hdrive_signals, which would pull in hdrive_log).
target_include_directories(hdrive_transport PRIVATE $<TARGET_PROPERTY:hdrive_signals,INTERFACE_INCLUDE_DIRECTORIES>)
hdrive_warnings(hdrive_transport)
