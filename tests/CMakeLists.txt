# Tests may read the source tree (parameter files, corpora); products never do.
add_compile_definitions(HDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One folder per component. HDRIVE_TEST_COMPONENTS limits the test folders configured
# (e.g. -DHDRIVE_TEST_COMPONENTS="model;control"); empty means all.
set(HDRIVE_TEST_COMPONENTS "" CACHE STRING "Test folders to configure (empty: all)")
set(all_components config cli runtime model twin control tuning params log signals transport nodes sim services tools bridge multihost vendor swap fuzz security package)
if(HDRIVE_TEST_COMPONENTS)
  set(all_components ${HDRIVE_TEST_COMPONENTS})
endif()
foreach(component ${all_components})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
