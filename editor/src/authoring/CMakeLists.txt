# The authoring library: one static library per concern folder, from the bottom up. A concern
# links the layers it USES and, through them, what those use (each list names only what is not
# reached already); docs/architecture.md draws the graph and says what each folder owns, and the
# `layering` test fails on an #include that points up it or across it.
labanseg_add_concern(io USES runtime
  PRIVATE_LIBS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF assimp::assimp)
labanseg_add_concern(picture USES io PRIVATE_LIBS PkgConfig::STB)
labanseg_add_concern(effort USES picture)
labanseg_add_concern(segmentation USES picture PRIVATE_LIBS nlohmann_json::nlohmann_json)
labanseg_add_concern(evaluation USES segmentation effort)
labanseg_add_concern(export USES segmentation
  PRIVATE_LIBS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
labanseg_add_concern(document USES export PRIVATE_LIBS nlohmann_json::nlohmann_json)
labanseg_add_concern(batch USES segmentation PRIVATE_LIBS nlohmann_json::nlohmann_json)

# labanseg::authoring: every concern, for the programs on top (CLI, editor app, plugin, samples).
add_library(labanseg_authoring INTERFACE)
add_library(labanseg::authoring ALIAS labanseg_authoring)
target_link_libraries(labanseg_authoring INTERFACE
  labanseg::batch labanseg::document labanseg::evaluation labanseg::export labanseg::segmentation labanseg::effort
  labanseg::picture labanseg::io)
