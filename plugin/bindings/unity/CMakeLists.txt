# The Unity binding (C#, P/Invoke over labanseg.h): Labanseg.dll compiled by Mono's mcs at C# 7.0
# with every warning an error, so the sources a Unity project copies are known to build
# (docs/engines/unity/README.md). plugin_mono_86_01 (tests/plugin) runs it against liblabanseg.
# Not compiled without mcs (Debian: mono-mcs).
find_program(LABANSEG_MCS mcs)
if(NOT LABANSEG_MCS)
  message(STATUS "labanseg Unity binding: not compiled (no mcs; Debian: mono-mcs)")
  return()
endif()
# C# 7.0: Debian's mcs (Mono 6.8) is the oldest compiler the binding must satisfy; Unity's is newer.
set(LABANSEG_MCS_FLAGS -nologo -langversion:7 -warn:4 -warnaserror+ CACHE INTERNAL "mcs flags")

set(sources ${CMAKE_CURRENT_SOURCE_DIR}/Labanseg.cs ${CMAKE_CURRENT_SOURCE_DIR}/LabansegNative.cs)
set(dll ${CMAKE_CURRENT_BINARY_DIR}/Labanseg.dll)
add_custom_command(OUTPUT ${dll}
  COMMAND ${LABANSEG_MCS} ${LABANSEG_MCS_FLAGS} -target:library -out:${dll} ${sources}
  DEPENDS ${sources}
  COMMENT "mcs: the Unity binding (Labanseg.dll)"
  VERBATIM)
add_custom_target(labanseg_unity_binding ALL DEPENDS ${dll})
set_target_properties(labanseg_unity_binding PROPERTIES ASSEMBLY_FILE ${dll})
