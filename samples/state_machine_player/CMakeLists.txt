# state_machine_player: plays the state machine of a labanseg .glb export (tinygltf + Eigen only).
# CTest: export five of the sample take's clips with a hand-written state machine, play it with
# scripted inputs; export eight clips of four motion types as one state per type and play their
# variations in sequence and at random; and a must-fail run on a missing file.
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

# Variations: two true spans of each of four labels, the label as motion type
# (sample_types.segments.json), exported with one state per type (`--states types`). Chained on
# end in take order, each state plays its variations in turn: the second entry of a state plays
# its second clip.
set(glb_types ${CMAKE_CURRENT_BINARY_DIR}/sample_types.glb)
add_test(NAME state_machine_player_types_export
         COMMAND labanseg export ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh
                 --segments ${here}/sample_types.segments.json --names ${here}/sample_types.names.txt
                 --states types --out ${glb_types})
set_tests_properties(state_machine_player_types_export PROPERTIES FIXTURES_SETUP state_machine_player_types_glb)
add_test(NAME state_machine_player_variations
         COMMAND state_machine_player ${glb_types} --seconds 8)
set_tests_properties(state_machine_player_variations PROPERTIES FIXTURES_REQUIRED state_machine_player_types_glb
  PASS_REGULAR_EXPRESSION "play 'type_0' variation 2/2 \\(sequence\\) \\(clip 'point_2'.*states visited: type_0\\[point_1\\] -> type_1\\[kick_1\\] -> type_2\\[wave_1\\] -> type_3\\[punch_1\\] -> type_0\\[point_2\\] -> type_1\\[kick_2\\] -> type_2\\[wave_2\\]\n")
# At random (--order random), from the generator seeded by --seed.
set(glb_random ${CMAKE_CURRENT_BINARY_DIR}/sample_types_random.glb)
add_test(NAME state_machine_player_random_export
         COMMAND labanseg export ${PROJECT_SOURCE_DIR}/assets/takes/sample.bvh
                 --segments ${here}/sample_types.segments.json --names ${here}/sample_types.names.txt
                 --states types --order random --out ${glb_random})
set_tests_properties(state_machine_player_random_export PROPERTIES FIXTURES_SETUP state_machine_player_random_glb)
add_test(NAME state_machine_player_random
         COMMAND state_machine_player ${glb_random} --seconds 20 --seed 7)
set_tests_properties(state_machine_player_random PROPERTIES FIXTURES_REQUIRED state_machine_player_random_glb
  PASS_REGULAR_EXPRESSION "variation [12]/2 \\(random\\)")
