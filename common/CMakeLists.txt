# Libraries. math-only targets (model, control) depend on Eigen alone: no middleware, no I/O.
foreach(component config cli runtime model twin control controller_loader tuning params log signals nodes transport service bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
