# hdrive_transport: typed publish/subscribe over a backend chosen per Participant (src/backend.h):
# Cyclone DDS (C API), Fast DDS 2.9 (fastddsgen types, SHM transport, data-sharing loans), or the
# in-memory backend for unit tests; fast-path topics between local processes over raw iceoryx,
# composed with the DDS backend for readers off this host (src/iox_fast_path.h).
# Public headers keep Cyclone types out (except messages.h, which includes the generated structs).
add_library(hdrive_transport STATIC
  src/transport_config.cpp
  src/security.cpp
  src/cyclone_config.cpp
  src/roudi.cpp
  src/domain_ports.cpp
  src/participant.cpp
  src/writer.cpp
  src/reader.cpp
  src/status.cpp
  src/loan_pool.cpp
  src/cyclone_participant.cpp
  src/cyclone_writer.cpp
  src/cyclone_reader.cpp
  src/cyclone_types.cpp
  src/cyclone_qos.cpp
  src/fast_participant.cpp
  src/fast_types.cpp
  src/fast_qos.cpp
  src/fast_writer.cpp
  src/fast_reader.cpp
  src/iox_path.cpp
  src/iox_fast_path.cpp
  src/match_monitor.cpp
  src/memory_bus.cpp
  src/memory_backend.cpp)
target_include_directories(hdrive_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# hdrive_cli is public: add_transport_flags registers the transport flags on a program's parser.
# hdrive_signals is public: topics.h derives kTopics from its generated message_table.h.
target_link_libraries(hdrive_transport PUBLIC hdrive_msg_cyclone hdrive_signals hdrive_config hdrive_cli PRIVATE hdrive_msg_fastdds fastrtps CycloneDDS::ddsc iceoryx_posh::iceoryx_posh yaml-cpp Threads::Threads)
# The X-macro field lists of hdrive/signals/messages.h drive the Fast DDS converters (header only).
target_link_libraries(hdrive_transport PRIVATE hdrive_runtime)
hdrive_warnings(hdrive_transport)
