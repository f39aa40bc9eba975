# Fuzz targets (docs/fuzzing.md): one file per target defining LLVMFuzzerTestOneInput over the
# real parsing code. With HDRIVE_FUZZ=ON (clang, scripts/fuzz) each links libFuzzer as
# fuzz_<target>; in the normal build each links replay_main.cpp as replay_<target> and CTest
# replays the committed corpus (fuzz.replay_<target>), and every regression input, a file
# corpus/<target>/regress-<name>, is also a test of its own (fuzz.<target>.<name>).
set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(hdrive_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS;INCLUDES" ${ARGN})
  if(HDRIVE_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} fuzz_${name}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe replay_${name})
    add_executable(${exe} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay_${name} COMMAND ${exe} ${_corpus}/${name})
    set_tests_properties(fuzz.replay_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
    file(GLOB regressions CONFIGURE_DEPENDS ${_corpus}/${name}/regress-*)
    foreach(r ${regressions})
      get_filename_component(rname ${r} NAME)
      string(REGEX REPLACE "^regress-" "" rname ${rname})
      add_test(NAME fuzz.${name}.${rname} COMMAND ${exe} ${r})
      set_tests_properties(fuzz.${name}.${rname} PROPERTIES LABELS fuzz TIMEOUT 60)
    endforeach()
  endif()
  hdrive_warnings(${exe})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${F_INCLUDES})
  target_link_libraries(${exe} PRIVATE ${F_LIBS})
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/fuzz)
endfunction()

hdrive_fuzz_target(cli LIBS hdrive_cli)
hdrive_fuzz_target(params LIBS hdrive_params)
hdrive_fuzz_target(deployment LIBS hdrive_service)
hdrive_fuzz_target(transport_args LIBS hdrive_transport)
# wire.h is header-only: the include folder of hdrive_service, without building that library.
hdrive_fuzz_target(command_decode LIBS hdrive_nodes hdrive_signals hdrive_msg_cyclone
                   INCLUDES $<TARGET_PROPERTY:hdrive_service,INTERFACE_INCLUDE_DIRECTORIES>
                            $<TARGET_PROPERTY:hdrive_transport,INTERFACE_INCLUDE_DIRECTORIES>)
hdrive_fuzz_target(log_reader LIBS hdrive_log)

# Regression tests of findings whose fix changes a result rather than a crash (UB that the GCC
# build would not notice): named gtests.
if(NOT HDRIVE_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzz_regressions.cpp)
  hdrive_gtest(fuzz_regression_tests SOURCES test_fuzz_regressions.cpp LIBS hdrive_log hdrive_service LABELS fuzz)
endif()

# The log_reader seed's origin (not a test): make_log_seed OUT.db.
if(NOT HDRIVE_FUZZ)
  add_executable(make_log_seed make_log_seed.cpp)
  hdrive_warnings(make_log_seed)
  target_link_libraries(make_log_seed PRIVATE hdrive_log hdrive_signals)
  set_target_properties(make_log_seed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/fuzz)
endif()
