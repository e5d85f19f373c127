# labanseg::authoring — one library per concern (src/authoring/CMakeLists.txt: io, picture,
# effort, segmentation, evaluation, export, document; no ImGui); the `labanseg` CLI; the
# `labanseg-editor` app.
add_subdirectory(src/authoring)

labanseg_layer(cli USES batch document evaluation DIRS editor/src/cli)
file(GLOB LABANSEG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp")
add_executable(labanseg ${LABANSEG_CLI_SOURCES})
target_link_libraries(labanseg PRIVATE labanseg::authoring nlohmann_json::nlohmann_json)
labanseg_warnings(labanseg)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/app/CMakeLists.txt")
  add_subdirectory(src/app)
endif()

target_compile_definitions(labanseg PRIVATE LABANSEG_DEFAULT_DATA_DIR="${LABANSEG_SHARED_DATA}"
                           LABANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LABANSEG_VERSION="${PROJECT_VERSION}")
# `cmake --build . --target bench` runs every benchmark (never part of the tests).
add_custom_target(bench COMMAND labanseg bench DEPENDS labanseg USES_TERMINAL)
