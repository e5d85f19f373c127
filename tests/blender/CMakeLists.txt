# Blender cross-check of the glTF export (import_check.py): Blender's importer must build the
# armature, the bound mesh and one action per clip from the .glb files that js_gltf_export_three
# writes (fixture gltf_exports). Registered only when `blender` is found when cmake runs
# (Debian: blender, plus python3-numpy for its glTF add-on); otherwise run the script by hand
# as docs/export.md shows.
find_program(LABANSEG_BLENDER blender)

# labanseg_blender_check(NAME WHY SCRIPT ARGS...): `blender -b --python SCRIPT -- ARGS` as test
# NAME when blender was found, else a test that says what goes unchecked (WHY) and is skipped
# (exit 77, as the scripts use when their inputs are missing).
function(labanseg_blender_check name why script)
  if(LABANSEG_BLENDER)
    add_test(NAME ${name}
             COMMAND ${LABANSEG_BLENDER} -b --factory-startup --python-exit-code 1
                     --python ${CMAKE_CURRENT_SOURCE_DIR}/${script} -- ${ARGN})
  else()
    add_test(NAME ${name}
             COMMAND sh -c "echo 'SKIPPED ${name}: blender was not found when cmake ran (Debian: blender); ${why}'; exit 77")
  endif()
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

if(LABANSEG_BUILD_EDITOR)
  # Blender cross-check of the BVH reader (bvh_fk_check.py): Blender's BVH importer against
  # load_bvh + forward_kinematics (dump_world_positions, tests/js) on Bandai-Namco clips (every
  # joint has position channels, which replace the OFFSET), a PERFORM clip and the fixtures
  # Blender can read.
  labanseg_blender_check(blender_bvh_fk "the BVH reader is not cross-checked against Blender"
    bvh_fk_check.py $<TARGET_FILE:dump_world_positions>
    ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_bow_normal_001.bvh
    ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_walk_happy_001.bvh
    ${LABANSEG_SHARED_DATA}/bandai1/dataset-1_kick_normal_001.bvh
    ${LABANSEG_SHARED_DATA}/perform-effort/walking_-1_-1_-1_0.bvh
    ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_chain.bvh
    ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_six_channel_child.bvh
    ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh/good_crlf_tabs_sci.bvh)
  set_tests_properties(blender_bvh_fk PROPERTIES TIMEOUT 300)

  # FBX written by Blender read back by labanseg (fbx_roundtrip_check.py, docs/fbx.md): a CMU
  # take that labanseg writes as BVH (write_take_bvh, fixture fbx_cmu_bvh) and two Bandai-Namco
  # BVHs, each imported by Blender and exported as binary FBX (metre Y-up, centimetre Z-up);
  # world positions, frames, rate and `labanseg segment` must agree with the BVH.
  add_executable(write_take_bvh ${PROJECT_SOURCE_DIR}/tests/tools/write_take_bvh.cpp)
  target_link_libraries(write_take_bvh PRIVATE labanseg::authoring)
  labanseg_warnings(write_take_bvh)
  set(fbx_out ${CMAKE_CURRENT_BINARY_DIR}/fbx_roundtrip)
  add_test(NAME blender_fbx_cmu_bvh
           COMMAND sh -c "mkdir -p '${fbx_out}' && if [ -f '${LABANSEG_SHARED_DATA}/cmu86/86_01.amc' ]; then '$<TARGET_FILE:write_take_bvh>' '${LABANSEG_SHARED_DATA}/cmu86/86_01.amc' '${fbx_out}/cmu86_01.bvh'; else echo 'SKIPPED (no shared data): cmu86/86_01.amc'; fi")
  set_tests_properties(blender_fbx_cmu_bvh PROPERTIES FIXTURES_SETUP fbx_cmu_bvh)
  labanseg_blender_check(blender_fbx_roundtrip "FBX exports of a tool nobody here wrote are not checked"
    fbx_roundtrip_check.py --dump $<TARGET_FILE:dump_world_positions> --labanseg $<TARGET_FILE:labanseg>
    --out ${fbx_out}
    cmu86_01=1:${fbx_out}/cmu86_01.bvh
    bandai_bow=0.01:${LABANSEG_SHARED_DATA}/bandai1/dataset-1_bow_normal_001.bvh
    bandai_walk=0.01:${LABANSEG_SHARED_DATA}/bandai1/dataset-1_walk_happy_001.bvh)
  set_tests_properties(blender_fbx_roundtrip PROPERTIES FIXTURES_REQUIRED fbx_cmu_bvh TIMEOUT 900)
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
