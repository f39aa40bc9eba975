# Transport tests: unit tests (gtest) and real-process tests over Cyclone DDS with SHM through
# one RouDi shared by a CTest fixture. Every test uses its own domain id (62..74, outside the
# ephemeral port range: docs/transport.md, "Domain ids") so tests run in parallel; every wait in the scripts has a timeout, and CTest TIMEOUT bounds each test.
add_executable(hdrive-transport-probe probe.cpp)
hdrive_warnings(hdrive-transport-probe)
target_link_libraries(hdrive-transport-probe PRIVATE hdrive_transport)
set_target_properties(hdrive-transport-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

hdrive_gtest(transport_config_tests SOURCES test_transport_config.cpp LIBS hdrive_transport yaml-cpp LABELS transport)
hdrive_gtest(transport_flags_tests SOURCES test_transport_flags.cpp LIBS hdrive_transport LABELS transport cli)
hdrive_gtest(transport_domain_ports_tests SOURCES test_domain_ports.cpp LIBS hdrive_transport LABELS transport)
hdrive_gtest(transport_pubsub_tests SOURCES test_pubsub.cpp LIBS hdrive_transport LABELS transport)
# The in-memory backend: no middleware, no RouDi (its own executable: it replaces operator new).
hdrive_gtest(transport_memory_tests SOURCES test_memory_backend.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/alloc_counter.cpp LIBS hdrive_transport LABELS transport)

get_filename_component(_src ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(_env "PROBE=$<TARGET_FILE:hdrive-transport-probe>;SRC=${_src};WORK=${CMAKE_BINARY_DIR}/tests/transport-work")
set(_dir ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME transport.roudi_start COMMAND bash ${_dir}/roudi_fixture.sh start)
add_test(NAME transport.roudi_stop COMMAND bash ${_dir}/roudi_fixture.sh stop)
set_tests_properties(transport.roudi_start PROPERTIES FIXTURES_SETUP roudi)
set_tests_properties(transport.roudi_stop PROPERTIES FIXTURES_CLEANUP roudi)
set_tests_properties(transport.roudi_start transport.roudi_stop PROPERTIES LABELS transport TIMEOUT 30 ENVIRONMENT "${_env}")

foreach(t shm_loans iox_network_reader udp_loopback supervision_liveliness supervision_deadline domain_isolation)
  add_test(NAME transport.${t} COMMAND bash ${_dir}/${t}.sh)
  set_tests_properties(transport.${t} PROPERTIES FIXTURES_REQUIRED roudi LABELS transport TIMEOUT 90 ENVIRONMENT "${_env}")
endforeach()
# Fast DDS backend and cross-vendor tests over DDS (domains 70..74), with shm off: they need
# no RouDi (shm_loans covers both vendors on the iceoryx fast path).
foreach(t fastdds_udp cross_vendor cross_vendor_incompatible)
  add_test(NAME transport.${t} COMMAND bash ${_dir}/${t}.sh)
  set_tests_properties(transport.${t} PROPERTIES LABELS "transport;fastdds" TIMEOUT 120 ENVIRONMENT "${_env}")
endforeach()
foreach(t bad_config roudi_absent)
  add_test(NAME transport.${t} COMMAND bash ${_dir}/${t}.sh)
  set_tests_properties(transport.${t} PROPERTIES LABELS transport TIMEOUT 90 SKIP_RETURN_CODE 77 ENVIRONMENT "${_env}")
endforeach()

# tests/interop is not in tests/CMakeLists.txt's component list (not ours to edit): add it here.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../interop ${CMAKE_BINARY_DIR}/tests/interop)
