# labanseg::authoring — loaders, training, baselines, evaluation, glTF export and the editor's
# document model (no ImGui); the `labanseg` CLI; the `labanseg-editor` app.

file(GLOB LABANSEG_AUTHORING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/authoring/*.cpp")
add_library(labanseg_authoring STATIC ${LABANSEG_AUTHORING_SOURCES})
add_library(labanseg::authoring ALIAS labanseg_authoring)
target_include_directories(labanseg_authoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(labanseg_authoring
  PUBLIC labanseg::runtime Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::STB)
labanseg_warnings(labanseg_authoring)

file(GLOB LABANSEG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp")
add_executable(labanseg ${LABANSEG_CLI_SOURCES})
target_link_libraries(labanseg PRIVATE labanseg::authoring nlohmann_json::nlohmann_json)
labanseg_warnings(labanseg)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/app/CMakeLists.txt")
  add_subdirectory(src/app)
endif()

target_compile_definitions(labanseg PRIVATE LABANSEG_DEFAULT_DATA_DIR="${LABANSEG_SHARED_DATA}"
                           LABANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `cmake --build . --target bench` runs every benchmark (never part of the tests).
add_custom_target(bench COMMAND labanseg bench DEPENDS labanseg USES_TERMINAL)
