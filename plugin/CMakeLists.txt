# labanseg::plugin — the shared library an engine binds (C99 header labanseg/labanseg.h), and
# labanseg::editor_panel — the embeddable editor panel (C++, labanseg/editor_panel.h) for hosts
# that run Dear ImGui. docs/plugin.md is the contract.
#
# liblabanseg.so links labanseg::runtime (the stream) and labanseg::authoring (the offline
# "segment a whole take" call runs the same make_method("lma") as the CLI and the editor, so a
# tool gets the CLI's segments) statically and exports only the labanseg_* C functions
# (-fvisibility=hidden, the export macro, and a version script as the final word).
if(NOT TARGET labanseg_authoring)
  message(STATUS "labanseg plugin: not built (needs LABANSEG_BUILD_EDITOR for the offline segmentation)")
  return()
endif()
labanseg_layer(plugin USES app DIRS plugin/src plugin/include
  INCLUDE_ROOTS plugin/include)

file(GLOB LABANSEG_PLUGIN_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/api_*.cpp")
add_library(labanseg_plugin SHARED ${LABANSEG_PLUGIN_SOURCES})
add_library(labanseg::plugin ALIAS labanseg_plugin)
set_target_properties(labanseg_plugin PROPERTIES
  OUTPUT_NAME labanseg
  EXPORT_NAME plugin
  VERSION ${PROJECT_VERSION}
  SOVERSION 2
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  PUBLIC_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/include/labanseg/labanseg.h")
target_include_directories(labanseg_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(labanseg_plugin PRIVATE LABANSEG_BUILDING_PLUGIN
                           LABANSEG_PLUGIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(labanseg_plugin PRIVATE labanseg::runtime labanseg::authoring)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(version_script "${CMAKE_CURRENT_SOURCE_DIR}/src/labanseg.map")
  target_link_options(labanseg_plugin PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--as-needed"
                      "LINKER:--version-script=${version_script}")
  if(NOT LABANSEG_SANITIZE)  # clang does not link its sanitizer runtimes into shared objects
    target_link_options(labanseg_plugin PRIVATE "LINKER:--no-undefined")
  endif()
  set_property(TARGET labanseg_plugin APPEND PROPERTY LINK_DEPENDS "${version_script}")
endif()
labanseg_warnings(labanseg_plugin)

# The embeddable panel: a static library the host links into its own executable beside its own
# Dear ImGui, so panel and host share one ImGui (one context, one allocator). Needs the editor
# app's panels (GLFW/ImGui/GL found by editor/src/app).
if(TARGET labanseg_editor_panels)
  add_library(labanseg_editor_panel STATIC src/editor_panel.cpp)
  add_library(labanseg::editor_panel ALIAS labanseg_editor_panel)
  target_include_directories(labanseg_editor_panel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(labanseg_editor_panel PUBLIC labanseg_editor_panels)
  labanseg_warnings(labanseg_editor_panel)
else()
  message(STATUS "labanseg editor panel: not built (the editor app's dependencies are missing)")
endif()

# Engine bindings built here (the other engines' files are in docs/engines/).
add_subdirectory(bindings/unity)
