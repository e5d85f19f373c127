cmake_minimum_required(VERSION 3.20)
project(labanseg VERSION 0.1.0 LANGUAGES C CXX)

# labanseg — segments motion capture into short meaningful motions with Laban Effort
# (Bouchard & Badler, MIG 2015). The folder graph (each folder uses only those below it) is
# docs/architecture.md; cmake/labanseg_layers.cmake records it for the targets and the check:
#   runtime <- io <- picture <- effort, segmentation <- evaluation, export <- document
#   <- CLI, editor app <- plugin <- samples
# Every dependency is a Debian package found through find_package or pkg-config.

option(LABANSEG_BUILD_EDITOR "Build the authoring library, CLI and editor app" ON)
option(LABANSEG_BUILD_SAMPLES "Build the samples (run by CTest)" ON)
option(LABANSEG_BUILD_TESTS "Build the doctest suites" ON)
option(LABANSEG_BUILD_PLUGIN "Build the C ABI plugin" ON)
option(LABANSEG_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(LABANSEG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/labanseg_warnings.cmake)
include(cmake/labanseg_layers.cmake)
include(cmake/labanseg_gl_tests.cmake)
if(LABANSEG_BUILD_FUZZERS)
  # Instrument every library for coverage so libFuzzer sees inside the parsers; only the fuzz
  # executables link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LABANSEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the shared real mocap lives (never copied into the repo). Tests that need it skip
# with a visible message when it is absent; CI sets LABANSEG_REQUIRE_DATA=1 to make that fail.
set(LABANSEG_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Real mocap corpus")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(LABANSEG_BUILD_EDITOR)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(TinyGLTF REQUIRED)
  # FBX takes (editor/src/authoring/io/fbx_*.cpp); docs/fbx.md says why Assimp.
  find_package(assimp 5.2 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)
endif()

if(LABANSEG_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(runtime)
if(LABANSEG_BUILD_EDITOR)
  add_subdirectory(editor)
endif()
if(LABANSEG_BUILD_PLUGIN AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/plugin/CMakeLists.txt")
  add_subdirectory(plugin)
endif()
include(cmake/labanseg_install.cmake)
if(LABANSEG_BUILD_SAMPLES AND LABANSEG_BUILD_EDITOR AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/samples/CMakeLists.txt")
  add_subdirectory(samples)
endif()
labanseg_write_layers("${PROJECT_BINARY_DIR}/layers.txt")
if(LABANSEG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
