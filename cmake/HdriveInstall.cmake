# The install layout, the exported CMake package (find_package(hdrive)) and the Debian package
# (cpack -G DEB, in the build folder):
#   bin/                        the services and the hdrive tool
#   lib/, include/              the libraries a controller plugin builds against (hdrive::control,
#                               hdrive::model, hdrive::twin; static, position independent)
#   lib/cmake/hdrive/           hdriveConfig.cmake
#   share/hdrive/               deploy/ (deployment examples, roudi.toml), sim/params/,
#                               dashboard/, scripts/plot_run.py, idl/ (common/runtime data_dir.h)
#   lib/systemd/system/         hdrive@.service and iox-roudi.service with the installed paths
# The build folder mirrors share/hdrive (build/share/hdrive links to the sources), so build/bin
# and an installed bin/ find their data files the same way and nothing reads the source tree's path.

set(HDRIVE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/hdrive)

# --- the build folder's mirror of share/hdrive
set(_share ${CMAKE_BINARY_DIR}/share/hdrive)
file(MAKE_DIRECTORY ${_share}/sim ${_share}/scripts)
foreach(_pair "deploy|deploy" "sim/params|sim/params" "services/hdrive/dashboard|dashboard"
              "scripts/plot_run.py|scripts/plot_run.py" "idl|idl")
  string(REPLACE "|" ";" _pair "${_pair}")
  list(GET _pair 0 _from)
  list(GET _pair 1 _to)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${_from} ${_share}/${_to} SYMBOLIC)
endforeach()

# --- programs and data
install(TARGETS hdrive hdrive-sim hdrive-servo hdrive-supervisor hdrive-logger hdrive-telemetry hdrive-bridge
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY deploy/ DESTINATION ${HDRIVE_INSTALL_DATADIR}/deploy PATTERN systemd EXCLUDE)
install(DIRECTORY sim/params/ DESTINATION ${HDRIVE_INSTALL_DATADIR}/sim/params)
install(FILES idl/hdrive.idl DESTINATION ${HDRIVE_INSTALL_DATADIR}/idl)
install(PROGRAMS scripts/plot_run.py DESTINATION ${HDRIVE_INSTALL_DATADIR}/scripts)
set(_web services/hdrive/dashboard)
install(FILES ${_web}/index.html ${_web}/dashboard.js ${_web}/dashboard.css DESTINATION ${HDRIVE_INSTALL_DATADIR}/dashboard)
# uPlot comes from npm (scripts/setup runs npm ci there); without it the page says what is missing.
install(FILES ${_web}/node_modules/uplot/dist/uPlot.iife.min.js ${_web}/node_modules/uplot/dist/uPlot.min.css
        DESTINATION ${HDRIVE_INSTALL_DATADIR}/dashboard/node_modules/uplot/dist OPTIONAL)
install(FILES ${_web}/node_modules/uplot/LICENSE DESTINATION ${HDRIVE_INSTALL_DATADIR}/dashboard/node_modules/uplot OPTIONAL)

# Controller plugins go here (the controller loader's default search folder, docs/controllers.md).
install(DIRECTORY DESTINATION lib/hdrive/controllers)  # literally lib/: the loader looks in <bin>/../lib

# --- systemd units with the installed paths: written at install time, so that `--prefix` and
# CPack's packaging prefix are the ones they name
foreach(_unit hdrive@.service iox-roudi.service)
  install(CODE "
    set(HDRIVE_UNIT_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    set(HDRIVE_UNIT_DATADIR \"\${CMAKE_INSTALL_PREFIX}/${HDRIVE_INSTALL_DATADIR}\")
    configure_file(${CMAKE_SOURCE_DIR}/deploy/systemd/${_unit}.in ${CMAKE_BINARY_DIR}/systemd/${_unit} @ONLY)")
  install(FILES ${CMAKE_BINARY_DIR}/systemd/${_unit} DESTINATION lib/systemd/system)
endforeach()
install(FILES deploy/systemd/hdrive.env.example DESTINATION ${HDRIVE_INSTALL_DATADIR}/deploy/systemd)

# --- the CMake package: the pure libraries (no middleware), as hdrive::<name>
set(_pkg_libs hdrive_model hdrive_twin hdrive_control)
foreach(_lib ${_pkg_libs})
  string(REPLACE "hdrive_" "" _name ${_lib})
  set_target_properties(${_lib} PROPERTIES EXPORT_NAME ${_name})
  install(DIRECTORY common/${_name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(TARGETS ${_pkg_libs} EXPORT hdriveTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hdriveTargets NAMESPACE hdrive:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrive)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/hdriveConfig.cmake.in ${CMAKE_BINARY_DIR}/hdriveConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrive)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hdriveConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hdriveConfig.cmake ${CMAKE_BINARY_DIR}/hdriveConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrive)

# --- the Debian package: exactly what `cmake --install` puts under CMAKE_INSTALL_PREFIX, library
# dependencies from dpkg-shlibdeps, the daemons and tools the binaries start named explicitly.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hdrive)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hdrive developers <hdrive@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Control stack for the underactuated H-drive (services, simulator, tools)")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iceoryx, python3")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-numpy, openssl, fastdds-tools")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
