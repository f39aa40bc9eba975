# hdrive: the operator and analysis tool (subcommands in one binary, build/bin/hdrive).
add_executable(hdrive main.cpp simulate.cpp analyze.cpp log_tool.cpp)
target_link_libraries(hdrive PRIVATE hdrive_cli hdrive_sim hdrive_params hdrive_log hdrive_model)
hdrive_warnings(hdrive)
