# live_input: streams a take through the runtime stream segmenter and prints what game code
# does with each motion (the body stream's ended events: span, limb, Effort -> action). It finds
# the shipped model assets/models/effort.lsm under the working folder or this source tree.
# CTest: the sample take as fast as possible with the shipped model, with the per-limb streams,
# with the untrained demonstration weights, a short real-time run, and a must-fail run on a
# missing file.
add_executable(live_input main.cpp)
target_link_libraries(live_input PRIVATE labanseg::authoring)
target_compile_definitions(live_input PRIVATE LABANSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
labanseg_warnings(live_input)

if(NOT LABANSEG_BUILD_TESTS)
  return()
endif()
set(sample_take ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh)
add_test(NAME live_input COMMAND live_input ${sample_take})
set_tests_properties(live_input PROPERTIES
  PASS_REGULAR_EXPRESSION "model: .*assets/models/effort.lsm.*summary: [1-9][0-9]* motions ended, [0-9]+ cancelled \\(body stream\\).* in 51\\.60 s of motion")
add_test(NAME live_input_limbs COMMAND live_input ${sample_take} --limbs --seconds 20)
set_tests_properties(live_input_limbs PROPERTIES
  PASS_REGULAR_EXPRESSION "\nlimb .*limb streams: [1-9][0-9]* ended")
add_test(NAME live_input_untrained COMMAND live_input ${sample_take} --untrained --seconds 10)
set_tests_properties(live_input_untrained PROPERTIES PASS_REGULAR_EXPRESSION "^!!! UNTRAINED MODEL")
add_test(NAME live_input_realtime COMMAND live_input ${sample_take} --realtime --seconds 2)
set_tests_properties(live_input_realtime PROPERTIES
  PASS_REGULAR_EXPRESSION "in 2\\.00 s of motion \\(wall 2\\.[0-3]")
add_test(NAME live_input_missing_file COMMAND live_input ${CMAKE_CURRENT_BINARY_DIR}/no_such_take.bvh)
set_tests_properties(live_input_missing_file PROPERTIES WILL_FAIL TRUE)
