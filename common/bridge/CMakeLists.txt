# hdrive_bridge: the hardware bridge's library (no middleware): device interface, comedi and
# emulated drivers, calibration and unit conversions, YAML configuration, BridgeNode (lifecycle,
# homing, interlocks). hdrive-bridge wraps BridgeNode with DDS.
pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)
file(GLOB bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hdrive_bridge ${bridge_sources})
target_include_directories(hdrive_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hdrive_bridge PUBLIC hdrive_model hdrive_signals hdrive_config PRIVATE yaml-cpp PkgConfig::COMEDI)
hdrive_warnings(hdrive_bridge)
