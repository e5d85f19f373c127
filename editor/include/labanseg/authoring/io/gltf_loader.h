// glTF / GLB reader (tinygltf): the joints of the first skin and one animation (first or
// named) as a take sampled at a uniform rate.
#pragma once

#include <cstdint>
#include <string>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// The most frames x joints an animation may resample to (~90 min of 60 joints at 30 fps). glTF
// is the one format whose take is made rather than read: a few keyframe bytes can span days.
constexpr std::uint64_t kGltfMaxSamples = 10'000'000;

// Reads `path` (.gltf or .glb). `animation` selects an animation by name; empty takes the
// first. `fps` is the rate the animation's keyframes are resampled to (rotations slerped).
Take load_gltf(const std::string& path, const std::string& animation = "", double fps = 30.0);
// Same, from bytes in memory (for fuzzing); `path` names them in errors. An animation that would
// resample to more than `max_samples` frames x joints is refused (InputError naming its length).
Take parse_gltf(const std::string& bytes, const std::string& path,
                const std::string& animation = "", double fps = 30.0,
                std::uint64_t max_samples = kGltfMaxSamples);

}  // namespace labanseg
