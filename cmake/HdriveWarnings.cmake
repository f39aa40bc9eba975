# hdrive_warnings(<target>): strict warnings, as errors, for the project's own code only.
# -Wno-maybe-uninitialized, -Wno-restrict: GCC 12 false positives (Eigen's fixed-size JacobiSVD; std::string
# concatenation, GCC PR105329).
# Generated code (idlc, fastddsgen) is compiled without them.
function(hdrive_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
      -Wno-maybe-uninitialized -Wno-restrict>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Werror>)
endfunction()

# hdrive_gtest(<name> SOURCES ... LIBS ...): one GoogleTest executable registered with CTest.
function(hdrive_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  hdrive_warnings(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
include(GoogleTest)
