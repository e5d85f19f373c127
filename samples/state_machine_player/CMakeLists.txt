# state_machine_player: plays the state machine of a labanseg .glb export (tinygltf + Eigen only).
# CTest: export five of the sample take's clips with a hand-written state machine, play it with
# scripted inputs, and a must-fail run on a missing file.
add_executable(state_machine_player main.cpp glb_animation.cpp)
target_link_libraries(state_machine_player PRIVATE TinyGLTF::TinyGLTF Eigen3::Eigen)
labanseg_warnings(state_machine_player)

if(NOT LABANSEG_BUILD_TESTS)
  return()
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(glb ${CMAKE_CURRENT_BINARY_DIR}/sample_clips.glb)
# Five true spans of the sample take (sample.segments.json) named by sample.names.txt, with the
# state machine of sample_state_machine.json (on_end, event and effort transitions).
add_test(NAME state_machine_player_export
         COMMAND labanseg export ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh
                 --segments ${here}/sample.segments.json --names ${here}/sample.names.txt
                 --state-machine ${here}/sample_state_machine.json --out ${glb})
set_tests_properties(state_machine_player_export PROPERTIES FIXTURES_SETUP state_machine_player_glb)
# The kick event at 1 s arrives during 'point' (no transition: ignored), the one at 2 s during
# 'pick_up' (-> kick); 'sudden' at 4 s interrupts 'wave' (-> punch); 'light' at 5 s is ignored;
# the second 'wave' ends with no on_end transition and no input left, which ends the run.
add_test(NAME state_machine_player
         COMMAND state_machine_player ${glb} --input 1.0:event:kick --input 2.0:event:kick
                 --input 4.0:effort:sudden --input 5.0:effort:light --seconds 30)
set_tests_properties(state_machine_player PROPERTIES FIXTURES_REQUIRED state_machine_player_glb
  PASS_REGULAR_EXPRESSION "states visited: point -> pick_up -> kick -> wave -> punch -> wave\nsampled [0-9]+ poses")
add_test(NAME state_machine_player_missing_file
         COMMAND state_machine_player ${CMAKE_CURRENT_BINARY_DIR}/no_such_file.glb)
set_tests_properties(state_machine_player_missing_file PROPERTIES WILL_FAIL TRUE)
