# hdrive: the operator and analysis tool (subcommands in one binary, build/bin/hdrive).
add_executable(hdrive main.cpp simulate.cpp study.cpp analyze.cpp log_tool.cpp log_play.cpp log_spectrum.cpp launcher.cpp operator_client.cpp
               graph_tools.cpp param_tool.cpp param_client.cpp events_tool.cpp topics_tool.cpp config_keys_tool.cpp demo.cpp security_init.cpp dashboard.cpp dashboard_server.cpp
               dashboard_foxglove.cpp)
target_link_libraries(hdrive PRIVATE hdrive_cli hdrive_runtime hdrive_sim hdrive_params hdrive_log hdrive_model hdrive_twin hdrive_service hdrive_tuning hdrive_bridge hdrive_config)
hdrive_warnings(hdrive)
# hdrive dashboard: Boost.Beast (header-only) and nlohmann-json from Debian; the page's files are
# served from the data folder's dashboard/ (its JavaScript dependencies from its node_modules,
# scripts/setup; runtime/data_dir.h).
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(hdrive PRIVATE Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(hdrive PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
# The services are started by `hdrive launch` and `hdrive demo` from the same directory.
add_dependencies(hdrive hdrive-sim hdrive-servo hdrive-supervisor hdrive-logger hdrive-telemetry)
