# doctest suites mirroring the source folders. Tests that need ../shared/data skip with a
# visible message when it is absent (a user's clone); CI sets LABANSEG_REQUIRE_DATA=1 so a
# skip fails the run there.
find_package(doctest REQUIRED)

add_library(labanseg_test_main STATIC test_main.cpp test_data.cpp)
target_include_directories(labanseg_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(labanseg_test_main PUBLIC doctest::doctest)
target_compile_definitions(labanseg_test_main PUBLIC
  LABANSEG_SHARED_DATA="${LABANSEG_SHARED_DATA}"
  LABANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LABANSEG_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB_RECURSE RUNTIME_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp")
add_executable(runtime_tests ${RUNTIME_TESTS})
target_link_libraries(runtime_tests PRIVATE labanseg::runtime labanseg_test_main)
# net_kernel_test reads the runtime's private kernel header (runtime/src/effort/net_kernel.h).
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
labanseg_warnings(runtime_tests)
add_test(NAME runtime_tests COMMAND runtime_tests)

if(LABANSEG_BUILD_EDITOR)
  # One suite per authoring concern (tests/authoring/<concern>/), linked with that concern alone
  # and the lower ones its fixtures need (a trained or synthetic Effort model), so each suite
  # also shows its concern links without the layers above it. Shared fixtures sit in
  # tests/authoring/.
  function(labanseg_concern_tests concern)
    file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/authoring/${concern}/*.cpp")
    add_executable(authoring_${concern}_tests ${sources})
    target_include_directories(authoring_${concern}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/authoring)
    target_link_libraries(authoring_${concern}_tests PRIVATE ${ARGN} labanseg_test_main)
    labanseg_warnings(authoring_${concern}_tests)
    add_test(NAME authoring_${concern}_tests COMMAND authoring_${concern}_tests)
  endfunction()
  labanseg_concern_tests(io labanseg::io nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
  # isolated_call_test reads the io concern's private header (editor/src/authoring/io).
  target_include_directories(authoring_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/editor/src/authoring/io)
  labanseg_concern_tests(picture labanseg::picture PkgConfig::STB)
  labanseg_concern_tests(effort labanseg::effort)
  labanseg_concern_tests(segmentation labanseg::segmentation labanseg::effort)
  labanseg_concern_tests(evaluation labanseg::evaluation)
  labanseg_concern_tests(export labanseg::export nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
  labanseg_concern_tests(batch labanseg::batch)
  labanseg_concern_tests(document labanseg::document labanseg::effort nlohmann_json::nlohmann_json)
  # Command-line behaviour (exit codes, one-line errors) is tested by scripts in cli/.
  file(GLOB CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
  foreach(script ${CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:labanseg> ${LABANSEG_SHARED_DATA})
  endforeach()
endif()

# Every public header compiles on its own (DESIGN.md): one generated translation unit per header
# of the runtime and of each authoring concern, including it twice (its guard), built with the
# rest, so a header that leans on what its includers happened to include first fails the build.
function(labanseg_header_check target link root)
  set(sources "")
  foreach(header ${ARGN})
    file(RELATIVE_PATH name ${root} ${header})  # as its users include it
    string(MAKE_C_IDENTIFIER ${name} id)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${name}\"\n#include \"${name}\"\n")
    list(APPEND sources ${tu})
  endforeach()
  add_library(${target} OBJECT ${sources})
  target_link_libraries(${target} PRIVATE ${link})
endfunction()
file(GLOB runtime_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/runtime/include/labanseg/runtime/*.h)
labanseg_header_check(header_check_runtime labanseg::runtime ${PROJECT_SOURCE_DIR}/runtime/include
                      ${runtime_headers})
if(LABANSEG_BUILD_EDITOR)
  foreach(concern io picture effort segmentation evaluation export document)
    file(GLOB headers CONFIGURE_DEPENDS
         ${PROJECT_SOURCE_DIR}/editor/include/labanseg/authoring/${concern}/*.h)
    labanseg_header_check(header_check_${concern} labanseg::${concern}
                          ${PROJECT_SOURCE_DIR}/editor/include ${headers})
  endforeach()
endif()

# The folder graph (docs/architecture.md): every #include of runtime, the authoring concerns, the
# CLI, the app, the plugin and the samples keeps to it; and the check itself rejects each kind of
# wrong edge put into a copy of the tree.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py
         ${PROJECT_BINARY_DIR}/layers.txt ${PROJECT_SOURCE_DIR})
add_test(NAME layering_rejects_wrong_edges
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers_test.sh ${PROJECT_SOURCE_DIR}
         ${PROJECT_BINARY_DIR}/layers.txt)
set_tests_properties(layering_rejects_wrong_edges PROPERTIES ENVIRONMENT "PYTHON=${Python3_EXECUTABLE}")

if(TARGET labanseg-editor)
  add_subdirectory(editor)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/js/CMakeLists.txt")
  add_subdirectory(js)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/blender/CMakeLists.txt")
  add_subdirectory(blender)
endif()
if(TARGET labanseg_plugin)
  add_subdirectory(plugin)
endif()
if(LABANSEG_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
