cmake_minimum_required(VERSION 3.25)
project(hdrive VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the loop code is benchmarked and run at kHz rates.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/HdriveWarnings.cmake)

# HDRIVE_FUZZ: the libFuzzer build of tests/fuzz (scripts/fuzz, docs/fuzzing.md), clang only.
# Everything is compiled with coverage and sanitizer instrumentation; only fuzz_* link libFuzzer.
option(HDRIVE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(HDRIVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HDRIVE_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of MCAP exports
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(CycloneDDS REQUIRED)
find_package(iceoryx_posh REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

# HDRIVE_SOURCE_DIR is defined for tests only (tests/CMakeLists.txt): binaries find their data
# files through the install layout (common/runtime data_dir.h, cmake/HdriveInstall.cmake).
add_compile_definitions(HDRIVE_VERSION="${PROJECT_VERSION}")
include(GNUInstallDirs)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(services)
add_subdirectory(tests)
add_subdirectory(bench)
include(cmake/HdriveInstall.cmake)
