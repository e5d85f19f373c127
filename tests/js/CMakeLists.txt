# Independent forward-kinematics check: three.js' BVHLoader (npm `three`, pinned by
# package-lock.json) against labanseg's load_bvh + forward_kinematics, on perform-effort clips and
# the hand-made fixtures. check_bvh_fk.mjs runs `npm ci` in this folder itself when node_modules
# is missing, and fails (never skips) when node or that install is unavailable.
if(NOT LABANSEG_BUILD_EDITOR)
  return()
endif()

# Prints a take's world joint positions as JSON (see the file's header).
add_executable(dump_world_positions ${PROJECT_SOURCE_DIR}/tests/tools/dump_world_positions.cpp)
target_link_libraries(dump_world_positions PRIVATE labanseg::authoring nlohmann_json::nlohmann_json)
labanseg_warnings(dump_world_positions)

find_program(LABANSEG_NODE node)
if(LABANSEG_NODE)
  add_test(NAME js_bvh_fk_three
           COMMAND ${LABANSEG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bvh_fk.mjs
                   --dump $<TARGET_FILE:dump_world_positions>
                   --data ${LABANSEG_SHARED_DATA}
                   --fixtures ${PROJECT_SOURCE_DIR}/tests/fixtures/bvh)
else()
  add_test(NAME js_bvh_fk_three
           COMMAND sh -c "echo 'js_bvh_fk_three: node was not found when cmake ran; install Node.js and npm (Debian: nodejs npm) and re-run cmake' >&2; exit 1")
endif()
set_tests_properties(js_bvh_fk_three PROPERTIES TIMEOUT 600)

# glTF export checked by the Khronos validator and three.js' GLTFLoader (check_gltf_export.mjs:
# exports of the sample take, CMU 86_01 and a PERFORM clip made by `labanseg export`; runs
# `npm ci` itself when node_modules lacks three or gltf-validator).
if(LABANSEG_NODE)
  add_test(NAME js_gltf_export_three
           COMMAND ${LABANSEG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gltf_export.mjs
                   --labanseg $<TARGET_FILE:labanseg>
                   --dump $<TARGET_FILE:dump_world_positions>
                   --data ${LABANSEG_SHARED_DATA}
                   --source ${PROJECT_SOURCE_DIR}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/gltf_export)
else()
  add_test(NAME js_gltf_export_three
           COMMAND sh -c "echo 'js_gltf_export_three: node was not found when cmake ran; install Node.js and npm (Debian: nodejs npm) and re-run cmake' >&2; exit 1")
endif()
set_tests_properties(js_gltf_export_three PROPERTIES TIMEOUT 600 FIXTURES_SETUP gltf_exports)
# Both node checks may run `npm ci` in this folder: never at the same time (ctest -j).
set_tests_properties(js_bvh_fk_three js_gltf_export_three PROPERTIES RESOURCE_LOCK tests_js_node_modules)
