# UI tests of labanseg-editor: the real window under Xvfb with Mesa's llvmpipe, driven by
# ImGui input (ui_driver.h). Registered only when xvfb-run exists (.ci/install-deps installs
# xvfb); the crash-recovery case runs in its own process (it forks the editor and kills it).
add_executable(editor_ui_tests editor_ui_test.cpp ui_driver.cpp)
target_link_libraries(editor_ui_tests PRIVATE labanseg_editor_app labanseg_test_main nlohmann_json::nlohmann_json)
target_include_directories(editor_ui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
labanseg_warnings(editor_ui_tests)

labanseg_gl_command(LABANSEG_XVFB)  # cmake/labanseg_gl_tests.cmake
if(NOT LABANSEG_XVFB)
  message(STATUS "editor UI tests: xvfb-run not found; not registered (apt-get install xvfb)")
  return()
endif()
add_test(NAME editor_ui_tests COMMAND ${LABANSEG_XVFB} $<TARGET_FILE:editor_ui_tests> "--test-case-exclude=*crash*,docs*")
add_test(NAME editor_crash_recovery COMMAND ${LABANSEG_XVFB} $<TARGET_FILE:editor_ui_tests> "--test-case=*crash*")
add_test(NAME editor_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_cli.sh $<TARGET_FILE:labanseg-editor>
         ${LABANSEG_SHARED_DATA} ${CMAKE_CURRENT_BINARY_DIR}/editor_cli_scratch)
set_tests_properties(editor_cli PROPERTIES ENVIRONMENT "LABANSEG_GL_PRELOAD=${LABANSEG_GL_PRELOAD}")
set(editor_tests editor_ui_tests editor_crash_recovery editor_cli)
# xvfb-run -a picks a free display by looking for lock files, which races when two start at
# once: one at a time. Leaks are checked (what Mesa and X11 keep until exit: tests/lsan.supp).
set_tests_properties(${editor_tests} PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb)
