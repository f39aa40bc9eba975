# Types generated from hdrive.idl at build time; nothing generated is committed.
# hdrive_idl_cyclone: C types and descriptors from idlc (XTypes type information on, the default).
# It is an INTERFACE library whose sources are compiled into every target linking it; link
# hdrive_msg_cyclone instead, which compiles the generated C once.
idlc_generate(TARGET hdrive_idl_cyclone FILES ${CMAKE_CURRENT_SOURCE_DIR}/hdrive.idl WARNINGS no-implicit-extensibility)

# hdrive_msg_cyclone: the generated C structs (hdrive_msg_MeasuredState, ...) and their Cyclone
# topic descriptors, compiled once as C; exposes the folder holding the generated hdrive.h.
add_library(hdrive_msg_cyclone STATIC)
target_link_libraries(hdrive_msg_cyclone PRIVATE hdrive_idl_cyclone PUBLIC CycloneDDS::ddsc)
target_include_directories(hdrive_msg_cyclone PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(hdrive_msg_cyclone hdrive_idl_cyclone_generate)
