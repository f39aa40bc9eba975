# hdrive: the operator and analysis tool (subcommands in one binary, build/bin/hdrive).
add_executable(hdrive main.cpp simulate.cpp study.cpp analyze.cpp log_tool.cpp log_play.cpp log_spectrum.cpp launcher.cpp operator_client.cpp
               graph_tools.cpp param_tool.cpp demo.cpp security_init.cpp)
target_link_libraries(hdrive PRIVATE hdrive_cli hdrive_sim hdrive_params hdrive_log hdrive_model hdrive_twin hdrive_service hdrive_tuning)
hdrive_warnings(hdrive)
# The services are started by `hdrive launch` and `hdrive demo` from the same directory.
add_dependencies(hdrive hdrive-sim hdrive-servo hdrive-supervisor hdrive-logger)
