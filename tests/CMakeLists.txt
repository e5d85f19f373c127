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

file(GLOB RUNTIME_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp")
add_executable(runtime_tests ${RUNTIME_TESTS})
target_link_libraries(runtime_tests PRIVATE labanseg::runtime labanseg_test_main)
# net_kernel_test reads the runtime's private kernel header (runtime/src/net_kernel.h).
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
labanseg_warnings(runtime_tests)
add_test(NAME runtime_tests COMMAND runtime_tests)

if(LABANSEG_BUILD_EDITOR)
  file(GLOB AUTHORING_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/authoring/*.cpp")
  add_executable(authoring_tests ${AUTHORING_TESTS})
  target_link_libraries(authoring_tests PRIVATE labanseg::authoring labanseg_test_main
                        nlohmann_json::nlohmann_json)
  labanseg_warnings(authoring_tests)
  add_test(NAME authoring_tests COMMAND authoring_tests)
  # Command-line behaviour (exit codes, one-line errors) is tested by scripts in cli/.
  file(GLOB CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
  foreach(script ${CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:labanseg> ${LABANSEG_SHARED_DATA})
  endforeach()
endif()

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
