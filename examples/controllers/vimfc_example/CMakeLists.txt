# An example controller plugin (docs/controllers.md): the VIMFC law of the report, written from
# hdrive's control building blocks, with its own outer-loop gains from its configuration.
# A standalone project: build it against an installed hdrive with
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<hdrive prefix> && cmake --build build
# and put build/libhdrive_controller_vimfc_example.so where the controller loader searches
# (HDRIVE_CONTROLLER_PATH, or <prefix>/lib/hdrive/controllers). hdrive's tests build it in-tree.
cmake_minimum_required(VERSION 3.25)
project(hdrive_controller_vimfc_example LANGUAGES CXX)

if(NOT TARGET hdrive::control)
  find_package(hdrive REQUIRED)
endif()
if(NOT TARGET yaml-cpp)
  find_package(yaml-cpp REQUIRED)
endif()

# The file name the loader looks for: libhdrive_controller_<name>.so, <name> = vimfc_example.
add_library(hdrive_controller_vimfc_example MODULE vimfc_example.cpp)
target_compile_features(hdrive_controller_vimfc_example PRIVATE cxx_std_20)
target_link_libraries(hdrive_controller_vimfc_example PRIVATE hdrive::control yaml-cpp)
# Only the three hdrive_controller_* functions are exported (HDRIVE_CONTROLLER_PLUGIN).
set_target_properties(hdrive_controller_vimfc_example PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                                 VISIBILITY_INLINES_HIDDEN ON)
