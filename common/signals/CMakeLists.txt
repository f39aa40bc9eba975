# hdrive_signals: middleware-free message structs mirroring idl/hdrive.idl, their field lists and
# the event codes. Header-only; nothing of the log (the log's rows of them: hdrive/log/log_rows.h).
#
# The field lists and the topic table come from idl/hdrive.idl and idl/topics.table alone:
# hdrive/signals/message_table.h is generated from them here, at configure time (a change of either
# re-runs the configuration), so a malformed table stops cmake with the file and line.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_idl ${PROJECT_SOURCE_DIR}/idl/hdrive.idl)
set(_table ${PROJECT_SOURCE_DIR}/idl/topics.table)
set(_generator ${PROJECT_SOURCE_DIR}/idl/generate_message_table.py)
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
file(MAKE_DIRECTORY ${_generated}/hdrive/signals)
execute_process(COMMAND ${Python3_EXECUTABLE} ${_generator} ${_idl} ${_table} ${_generated}/hdrive/signals/message_table.h
                RESULT_VARIABLE _rc ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "hdrive/signals/message_table.h not generated:\n${_err}")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_idl} ${_table} ${_generator})

add_library(hdrive_signals INTERFACE)
target_include_directories(hdrive_signals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include ${_generated})
