if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/simulate/CMakeLists.txt)
  add_subdirectory(simulate)
endif()
