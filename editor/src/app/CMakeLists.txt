# labanseg-editor: GLFW + Dear ImGui 1.86 (Debian libimgui-dev; its libimgui.a holds the GLFW
# and OpenGL3 backends) + OpenGL 3.3 core (entry points straight from Mesa's libGL with
# GL_GLEXT_PROTOTYPES; no loader library) + GLM for the viewport maths.
#   labanseg_editor_panels  the panels and their job runner, drawable into any ImGui context
#                           (labanseg/editor_panels.h; the plugin embeds them)
#   labanseg_editor_app     the application around them (window, menus, files, autosave)
#   labanseg-editor         main.cpp
# Skipped with a message when a dependency is missing.

# Declared before the dependency checks: the layering check reads these sources either way.
labanseg_layer(app USES document effort
  DIRS editor/src/app editor/include/labanseg/editor_panels.h INCLUDE_ROOTS editor/src/app)

find_package(glfw3 3.3 QUIET)
find_package(glm QUIET)
find_package(OpenGL QUIET)
find_package(Threads REQUIRED)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)

if(NOT glfw3_FOUND OR NOT glm_FOUND OR NOT OpenGL_OpenGL_FOUND OR NOT IMGUI_FOUND)
  message(STATUS "labanseg-editor: not built (needs libglfw3-dev, libglm-dev, libgl1-mesa-dev, libimgui-dev)")
  return()
endif()

add_library(labanseg_editor_panels STATIC
  editor_panels.cpp
  segmentation_jobs.cpp
  skeleton_renderer.cpp
  viewport_panel.cpp
  timeline_panel.cpp
  heatmap_panel.cpp
  effort_panel.cpp
  params_panel.cpp
  state_machine_panel.cpp)
target_include_directories(labanseg_editor_panels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(labanseg_editor_panels
  PUBLIC labanseg::authoring PkgConfig::IMGUI glm::glm OpenGL::GL Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
labanseg_warnings(labanseg_editor_panels)

add_library(labanseg_editor_app STATIC editor_app.cpp file_browser.cpp recent_files.cpp)
target_link_libraries(labanseg_editor_app
  PUBLIC labanseg_editor_panels glfw PkgConfig::STB
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(labanseg_editor_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(labanseg_editor_app PRIVATE
  LABANSEG_DEFAULT_EFFORT_MODEL="${PROJECT_SOURCE_DIR}/assets/models/effort.lsm")
labanseg_warnings(labanseg_editor_app)

add_executable(labanseg-editor main.cpp)
target_link_libraries(labanseg-editor PRIVATE labanseg_editor_app)
labanseg_warnings(labanseg-editor)
