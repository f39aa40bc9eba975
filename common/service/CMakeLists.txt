# hdrive_service: what the service processes share: wire adapters between signals and the
# transport's types, typed endpoints, the deployment file, status reporting and the main shell.
file(GLOB service_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_service ${service_sources})
target_include_directories(hdrive_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_service PUBLIC hdrive_transport hdrive_signals hdrive_nodes hdrive_params
                      hdrive_runtime hdrive_log hdrive_cli hdrive_config yaml-cpp)
# libsystemd only for sd_notify (readiness and watchdog under systemd; src/sd_notify.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(hdrive_service PRIVATE PkgConfig::SYSTEMD)
hdrive_warnings(hdrive_service)

# Layers point one way (issue 15): the service shell builds on the nodes and their configuration,
# never on the in-process simulator. Checked once the whole tree is configured (DEFER), over
# everything hdrive_service links, directly or through other targets, so a link added anywhere
# later fails the configure step.
function(hdrive_check_not_linked target forbidden why)
  get_target_property(_todo ${target} LINK_LIBRARIES)
  set(_seen "")
  while(_todo)
    list(POP_FRONT _todo _lib)
    # Static libraries pass their private dependencies on as $<LINK_ONLY:lib>.
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" _lib "${_lib}")
    if(NOT TARGET "${_lib}" OR _lib IN_LIST _seen)
      continue()
    endif()
    list(APPEND _seen ${_lib})
    get_target_property(_real ${_lib} ALIASED_TARGET)
    if(_real)
      set(_lib ${_real})
    endif()
    if(_lib STREQUAL forbidden)
      message(FATAL_ERROR "${target} links ${forbidden}, directly or through another target: ${why}")
    endif()
    get_target_property(_next ${_lib} INTERFACE_LINK_LIBRARIES)
    if(_next)
      list(APPEND _todo ${_next})
    endif()
  endwhile()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL hdrive_check_not_linked hdrive_service hdrive_sim
                    "the service shell must not depend on the in-process simulator (node configurations: hdrive_nodes)")
