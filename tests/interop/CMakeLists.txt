# Independent subscribers that use only the vendor APIs and idl/hdrive.idl (never the hdrive
# transport layer), and tests that run each against the probe publisher on both vendors.
add_executable(hdrive-interop-cyclone-sub cyclone_sub.c)
hdrive_warnings(hdrive-interop-cyclone-sub)
target_link_libraries(hdrive-interop-cyclone-sub PRIVATE hdrive_msg_cyclone CycloneDDS::ddsc m)

add_executable(hdrive-interop-cyclone-intruder cyclone_intruder.c)
hdrive_warnings(hdrive-interop-cyclone-intruder)
target_link_libraries(hdrive-interop-cyclone-intruder PRIVATE hdrive_msg_cyclone CycloneDDS::ddsc)
add_executable(hdrive-interop-cyclone-param-intruder cyclone_param_intruder.c)
hdrive_warnings(hdrive-interop-cyclone-param-intruder)
target_link_libraries(hdrive-interop-cyclone-param-intruder PRIVATE hdrive_msg_cyclone CycloneDDS::ddsc)

add_executable(hdrive-interop-fastdds-sub fastdds_sub.cpp)
hdrive_warnings(hdrive-interop-fastdds-sub)
target_link_libraries(hdrive-interop-fastdds-sub PRIVATE hdrive_msg_fastdds fastrtps)
set_target_properties(hdrive-interop-cyclone-sub hdrive-interop-cyclone-intruder hdrive-interop-cyclone-param-intruder hdrive-interop-fastdds-sub PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(_env "PROBE=$<TARGET_FILE:hdrive-transport-probe>;CYCLONE_SUB=$<TARGET_FILE:hdrive-interop-cyclone-sub>;FASTDDS_SUB=$<TARGET_FILE:hdrive-interop-fastdds-sub>;WORK=${CMAKE_BINARY_DIR}/tests/interop-work")
set(_domain 218)
foreach(sub cyclone fastdds)
  foreach(vendor cyclonedds fastdds)
    add_test(NAME interop.${sub}_sub_from_${vendor} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop.sh ${sub} ${vendor} ${_domain})
    set_tests_properties(interop.${sub}_sub_from_${vendor} PROPERTIES LABELS "transport;fastdds" TIMEOUT 90 ENVIRONMENT "${_env}")
    math(EXPR _domain "${_domain} + 1")
  endforeach()
endforeach()
