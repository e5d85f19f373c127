# engine_host: a tiny GLFW + Dear ImGui "engine" embedding the labanseg editor panel
# (labanseg::editor_panel) and streaming its character through the C ABI (labanseg::plugin).
# CTest (when xvfb-run exists): a headless run on the sample take writes a screenshot with the
# panels' proposals and the console's motions (body ended events); a must-fail run on a missing
# take.
if(NOT TARGET labanseg_editor_panel OR NOT TARGET labanseg_plugin)
  message(STATUS "engine_host: not built (needs the plugin and the editor panels)")
  return()
endif()
find_package(glfw3 3.3 REQUIRED)
add_executable(engine_host main.cpp)
target_link_libraries(engine_host PRIVATE labanseg::editor_panel labanseg::plugin glfw PkgConfig::STB)
labanseg_warnings(engine_host)

if(NOT LABANSEG_BUILD_TESTS)
  return()
endif()
labanseg_gl_command(gl_run)  # cmake/labanseg_gl_tests.cmake
if(NOT gl_run)
  message(STATUS "engine_host test: xvfb-run not found; not registered")
  return()
endif()
set(model ${PROJECT_SOURCE_DIR}/assets/models/effort.lsm)
add_test(NAME engine_host COMMAND ${gl_run} $<TARGET_FILE:engine_host>
         ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh --model ${model}
         --screenshot ${CMAKE_CURRENT_BINARY_DIR}/engine_host.png --frames 6 --game-seconds 20)
set_tests_properties(engine_host PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*engine_host.png \\([0-9]+ frames pushed, [1-9][0-9]* events, [1-9][0-9]* motions ended\\)"
  TIMEOUT 300 RESOURCE_LOCK xvfb)
add_test(NAME engine_host_missing_take COMMAND ${gl_run} $<TARGET_FILE:engine_host>
         ${CMAKE_CURRENT_BINARY_DIR}/no_such_take.bvh --model ${model} --screenshot ${CMAKE_CURRENT_BINARY_DIR}/none.png)
set_tests_properties(engine_host_missing_take PROPERTIES WILL_FAIL TRUE TIMEOUT 120 RESOURCE_LOCK xvfb)
