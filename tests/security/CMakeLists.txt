# DDS Security tests (docs/security.md): real processes on loopback UDP, each test on its own
# domain (225..229; secured domains end at 230), each with its own `hdrive security init` folder.
# They need no RouDi: a secured participant never uses shared memory.
get_filename_component(_src ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(_env "PROBE=$<TARGET_FILE:hdrive-transport-probe>;HDRIVE=$<TARGET_FILE:hdrive>;SERVO=$<TARGET_FILE:hdrive-servo>;SRC=${_src};WORK=${CMAKE_BINARY_DIR}/tests/security-work")
set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME security.init COMMAND bash ${_dir}/init.sh)
# access.sh CASE VENDOR DOMAIN: unauthenticated | no_permission | permitted.
set(_domain 225)
foreach(vendor cyclonedds fastdds)
  foreach(case unauthenticated no_permission permitted)
    add_test(NAME security.${case}.${vendor} COMMAND bash ${_dir}/access.sh ${case} ${vendor} ${_domain})
  endforeach()
  math(EXPR _domain "${_domain} + 1")
endforeach()
add_test(NAME security.bad_files COMMAND bash ${_dir}/bad_files.sh)
add_test(NAME security.mixed_vendors COMMAND bash ${_dir}/mixed_vendors.sh)
get_property(_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_tests} PROPERTIES LABELS security TIMEOUT 60 ENVIRONMENT "${_env}")
# The three cases of one vendor share its domain: never at the same time.
set_tests_properties(security.unauthenticated.cyclonedds security.no_permission.cyclonedds security.permitted.cyclonedds
                     PROPERTIES RESOURCE_LOCK security_domain_225)
set_tests_properties(security.unauthenticated.fastdds security.no_permission.fastdds security.permitted.fastdds
                     PROPERTIES RESOURCE_LOCK security_domain_226)
