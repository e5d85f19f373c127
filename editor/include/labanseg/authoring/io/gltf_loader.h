// glTF / GLB reader (tinygltf): the joints of the first skin and one animation (first or
// named) as a take sampled at a uniform rate.
#pragma once

#include <string>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// Reads `path` (.gltf or .glb). `animation` selects an animation by name; empty takes the
// first. `fps` is the rate the animation's keyframes are resampled to (rotations slerped).
Take load_gltf(const std::string& path, const std::string& animation = "", double fps = 30.0);
// Same, from bytes in memory (for fuzzing); `path` names them in errors.
Take parse_gltf(const std::string& bytes, const std::string& path,
                const std::string& animation = "", double fps = 30.0);

}  // namespace labanseg
