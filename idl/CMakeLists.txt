# Types generated from hdrive.idl at build time; nothing generated is committed.
# hdrive_idl_cyclone: C types and descriptors from idlc (XTypes type information on, the default).
idlc_generate(TARGET hdrive_idl_cyclone FILES ${CMAKE_CURRENT_SOURCE_DIR}/hdrive.idl WARNINGS no-implicit-extensibility)
