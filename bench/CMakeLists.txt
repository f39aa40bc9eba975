# Benchmarks; run by scripts/bench (docs/performance.md), never by CTest.

# Google Benchmark cases of the math kernels (bench_*.cpp).
if(TARGET hdrive_control)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    hdrive_warnings(${name})
    target_link_libraries(${name} PRIVATE hdrive_model hdrive_control benchmark::benchmark)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()
  # bench_model also times the twin's plant and hdrive simulate's loop with its log.
  target_link_libraries(bench_model PRIVATE hdrive_sim hdrive_params)
  target_compile_definitions(bench_model PRIVATE HDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# hdrive_bench_program(NAME SOURCE LIBS...): a stand-alone measurement program in build/bench.
function(hdrive_bench_program name src)
  add_executable(${name} ${src})
  hdrive_warnings(${name})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

# Transport floor and our transport: ping-pong latency programs (pingpong.h).
if(TARGET hdrive_transport AND TARGET hdrive_cli)
  hdrive_bench_program(hdrive-bench-iox-pingpong iox_pingpong.cpp
                       hdrive_transport hdrive_msg_cyclone hdrive_cli iceoryx_posh::iceoryx_posh)
  hdrive_bench_program(hdrive-bench-transport-pingpong transport_pingpong.cpp hdrive_transport hdrive_cli)
endif()

# Logger throughput and cost.
if(TARGET hdrive_log AND TARGET hdrive_signals AND TARGET hdrive_cli)
  hdrive_bench_program(hdrive-bench-log-rate log_rate.cpp hdrive_log hdrive_signals hdrive_cli)
endif()

# The closed loop of the running service graph, timed at the plant source (graph_plant.cpp).
if(TARGET hdrive_service)
  hdrive_bench_program(hdrive-bench-plant graph_plant.cpp hdrive_service)
endif()
