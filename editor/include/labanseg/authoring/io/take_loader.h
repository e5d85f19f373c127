// Opening a take from any supported file (DESIGN.md data flow, first arrow).
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

struct LoadOptions {
  // ASF/AMC: the skeleton file for an .amc. Empty: the .asf beside it whose name the .amc's
  // starts with, up to a separator (86_01.amc -> 86.asf, HDM_dg_06-03_03_120.amc ->
  // HDM_dg.asf; the longest such), else the only .asf in that folder.
  std::string asf_path;
  // glTF: the animation, FBX: the animation stack to read, by name (the CLI's --take NAME);
  // empty: the first. `labanseg info` lists them (Take::animations for FBX).
  std::string animation;
  // A role-map JSON file (take_roles.h) for the take's joint roles; empty: every role is
  // detected from the names. load_take itself does not read it: the callers that give a take
  // its roles (take_roles(take, options.roles_path), the editor, eval) do.
  std::string roles_path;
};

// The extensions load_take reads as takes, lower case with the dot: .bvh .amc .c3d .gltf .glb
// .fbx (file browsers and folder scans list these; .asf is the skeleton beside an .amc).
const std::vector<std::string>& take_extensions();
// take_extensions() for messages: ".bvh, .amc, .c3d, .gltf, .glb, .fbx".
std::string take_extensions_text();
// True when `path`'s extension, in any case, is one of take_extensions().
bool is_take_extension(const std::string& path);

// Reads a take, choosing the reader by extension (.bvh, .amc, .asf+.amc, .c3d, .gltf, .glb,
// .fbx). Throws InputError ("PATH:LINE: ..." or "PATH: byte N: ...") on anything it cannot read.
Take load_take(const std::string& path, const LoadOptions& options = {});

// Reads a whole file into memory; throws InputError when it cannot be opened or read, or
// is larger than `max_bytes`.
std::string read_file_bytes(const std::string& path, std::size_t max_bytes = std::size_t(1) << 31);

}  // namespace labanseg
