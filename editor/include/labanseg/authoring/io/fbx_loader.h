// FBX reader (binary 7.x and ASCII, through Assimp 5.2): the skeleton of the node hierarchy and
// one animation stack as a take, in the take's conventions (take.h: Y up, metres).
//
// - Skeleton: the nodes that are skin-cluster links (bones of a skinned mesh) or carry animation
//   curves; mesh, camera and helper nodes are left out, except a node lying between two of them
//   in the hierarchy, which is kept so the chain stays connected. Animated Null nodes (an
//   exporter's armature object) count only when nothing else is animated.
// - Motion: the stack named `stack` (empty: the first), sampled on its own frames at the file's
//   rate (GlobalSettings TimeMode; 30 fps with a note when the file states none). Keys between
//   frames are interpolated linearly (rotations slerped); FBX curve tangents are not read
//   (Assimp 5.2 does not expose them), so a file keyed on every frame is exact and a sparsely
//   keyed one is approximated between keys.
// - Every node's transform follows FBX's chain (translation, rotation offset and pivot,
//   pre-rotation, rotation, post-rotation, scaling offset and pivot, scaling), composed along the
//   whole hierarchy, then made relative to the parent joint: the take's forward kinematics
//   reproduces the file's world joint positions.
// - Units and axes: UnitScaleFactor (centimetres per unit) and the Up/Front/Coord axes of
//   GlobalSettings are applied, so a centimetre Z-up file and a metre Y-up file of one motion
//   give one take.
// - Take::animations lists every stack with its length; Take::notes say which was read, the
//   rate, units and axes.
// Errors: InputError "PATH: ..." (one line) for a file that is not FBX 7.x, is truncated or
// corrupt (Assimp's message), has no animation stack, has no skeleton, names an unknown stack,
// or would resample to more than `max_samples` frames x joints.
#pragma once

#include <cstdint>
#include <string>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// The most frames x joints a stack may sample to (as kGltfMaxSamples: ~90 min of 60 joints at
// 30 fps); a few curve keys can span days.
constexpr std::uint64_t kFbxMaxSamples = 10'000'000;

// Reads `path` (.fbx). `stack` selects an animation stack by name; empty takes the first.
Take load_fbx(const std::string& path, const std::string& stack = "");
// Same, from bytes in memory (for fuzzing); `path` names them in errors.
Take parse_fbx(const std::string& bytes, const std::string& path, const std::string& stack = "",
               std::uint64_t max_samples = kFbxMaxSamples);

}  // namespace labanseg
