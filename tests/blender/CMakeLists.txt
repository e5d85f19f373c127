# Blender cross-check of the glTF export (import_check.py): Blender's importer must build the
# armature, the bound mesh and one action per clip from the .glb files that js_gltf_export_three
# writes (fixture gltf_exports). Registered only when `blender` is found when cmake runs
# (Debian: blender, plus python3-numpy for its glTF add-on); otherwise run the script by hand
# as docs/export.md shows.
find_program(LABANSEG_BLENDER blender)

# Blender cross-check of the BVH reader (bvh_fk_check.py): Blender's BVH importer against
# load_bvh + forward_kinematics (dump_world_positions, tests/js) on Bandai-Namco clips (every
# joint has position channels, which replace the OFFSET), a PERFORM clip and the fixtures
# Blender can read. Registered always; without blender it is skipped with a visible message.
if(LABANSEG_BUILD_EDITOR)
  if(LABANSEG_BLENDER)
    add_test(NAME blender_bvh_fk
             COMMAND ${LABANSEG_BLENDER} -b --factory-startup --python-exit-code 1
                     --python ${CMAKE_CURRENT_SOURCE_DIR}/bvh_fk_check.py
                     -- $<TARGET_FILE:dump_world_positions>
                     ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_bow_normal_001.bvh
                     ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_walk_happy_001.bvh
                     ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_kick_normal_001.bvh
                     ${LABANSEG_SHARED_DATA}/perform-effort/walking_-1_-1_-1_0.bvh
                     ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_chain.bvh
                     ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_six_channel_child.bvh
                     ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_crlf_tabs_sci.bvh)
  else()
    add_test(NAME blender_bvh_fk
             COMMAND sh -c "echo 'SKIPPED blender_bvh_fk: blender was not found when cmake ran (Debian: blender); the BVH reader is not cross-checked against Blender'; exit 77")
  endif()
  set_tests_properties(blender_bvh_fk PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(NOT LABANSEG_BLENDER OR NOT LABANSEG_BUILD_EDITOR)
  message(STATUS "blender not found: the Blender glTF import check is not registered")
  return()
endif()
add_test(NAME blender_gltf_import
         COMMAND ${LABANSEG_BLENDER} -b --factory-startup --python-exit-code 1
                 --python ${CMAKE_CURRENT_SOURCE_DIR}/import_check.py
                 -- ${PROJECT_BINARY_DIR}/tests/js/gltf_export)
set_tests_properties(blender_gltf_import PROPERTIES FIXTURES_REQUIRED gltf_exports TIMEOUT 600)
