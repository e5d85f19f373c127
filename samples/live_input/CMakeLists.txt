# live_input: streams a take through the runtime stream segmenter and prints what game code
# does with each event (Effort -> action). CTest: the sample take as fast as possible with the
# default model, a short real-time run, and a must-fail run on a missing file.
add_executable(live_input main.cpp)
target_link_libraries(live_input PRIVATE labanseg::authoring)
labanseg_warnings(live_input)

if(NOT LABANSEG_BUILD_TESTS)
  return()
endif()
set(sample_take ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh)
set(default_model ${PROJECT_SOURCE_DIR}/assets/models/effort.lsm)
if(EXISTS ${default_model})
  set(model_args --model ${default_model})
endif()
add_test(NAME live_input COMMAND live_input ${sample_take} ${model_args})
set_tests_properties(live_input PROPERTIES
  PASS_REGULAR_EXPRESSION "events: [1-9][0-9]* in 51\\.60 s of motion")
add_test(NAME live_input_realtime COMMAND live_input ${sample_take} ${model_args} --realtime --seconds 2)
set_tests_properties(live_input_realtime PROPERTIES
  PASS_REGULAR_EXPRESSION "in 2\\.00 s of motion \\(wall 2\\.[0-3]")
add_test(NAME live_input_missing_file COMMAND live_input ${CMAKE_CURRENT_BINARY_DIR}/no_such_take.bvh)
set_tests_properties(live_input_missing_file PROPERTIES WILL_FAIL TRUE)
