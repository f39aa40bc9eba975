# hdrive_service: what the service processes share: wire adapters between signals and the
# transport's types, typed endpoints, the deployment file, status reporting and the main shell.
file(GLOB service_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_service ${service_sources})
target_include_directories(hdrive_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_service PUBLIC hdrive_transport hdrive_signals hdrive_sim hdrive_params
                      hdrive_runtime hdrive_log hdrive_cli hdrive_config yaml-cpp)
# libsystemd only for sd_notify (readiness and watchdog under systemd; src/sd_notify.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(hdrive_service PRIVATE PkgConfig::SYSTEMD)
hdrive_warnings(hdrive_service)
