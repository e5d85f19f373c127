# Blender cross-check of the glTF export (import_check.py): Blender's importer must build the
# armature, the bound mesh and one action per clip from the .glb files that js_gltf_export_three
# writes (fixture gltf_exports). Registered only when `blender` is found when cmake runs
# (Debian: blender, plus python3-numpy for its glTF add-on); otherwise run the script by hand
# as docs/export.md shows.
find_program(LABANSEG_BLENDER blender)
if(NOT LABANSEG_BLENDER OR NOT LABANSEG_BUILD_EDITOR)
  message(STATUS "blender not found: the Blender glTF import check is not registered")
  return()
endif()
add_test(NAME blender_gltf_import
         COMMAND ${LABANSEG_BLENDER} -b --factory-startup --python-exit-code 1
                 --python ${CMAKE_CURRENT_SOURCE_DIR}/import_check.py
                 -- ${PROJECT_BINARY_DIR}/tests/js/gltf_export)
set_tests_properties(blender_gltf_import PROPERTIES FIXTURES_REQUIRED gltf_exports TIMEOUT 600)
