// BVH writer: a Take as BVH text that parse_bvh (and Blender, three.js) read back.
//
// What is written:
// - HIERARCHY in depth-first order from each root (several ROOTs when the take has several),
//   children in skeleton order. OFFSETs are rest_translation in metres, except the root's,
//   which is 0 0 0: a root's position channels hold its whole translation, so readers that add
//   the channels to the OFFSET (three.js) and readers that replace it (parse_bvh, Blender)
//   agree on the root.
// - CHANNELS: a root has 6 (Xposition Yposition Zposition Zrotation Xrotation Yrotation); any
//   other joint has 3 (Zrotation Xrotation Yrotation), or 6 when its translation ever differs
//   from rest_translation by more than 1e-9 m; position channels are then the whole local
//   translation, which replaces the OFFSET as parse_bvh and Blender read it (three.js adds
//   them, so for such joints it disagrees). A joint whose translation is 0 on every frame while
//   its rest_translation is not reads back with its OFFSET (parse_bvh's fallback).
// - A joint with no children and no channels named "<parent>_end" (or "<parent>_end_N")
//   becomes an End Site; any other childless joint gets a zero-length End Site, which a reader
//   turns into an extra joint "<name>_end".
// - Rotations: the local rotation of every frame as intrinsic Z-X-Y Euler angles in degrees,
//   R = Rz * Rx * Ry, each channel unwrapped to the value nearest the previous frame's.
//   Joint::rest_rotation is not written: BVH's rest pose has no rotation, and Take::local
//   already holds the complete local rotation, so world transforms are preserved and a reader
//   returns rest_rotation = identity.
// - Numbers with 6 decimals ("-0.000000" written as "0.000000"); lengths in metres, so a
//   reader using the 10-unit rule (bvh_loader.cpp) reads them back as metres for any skeleton
//   spanning at most 10 m. World positions after a round trip agree within ~1e-6 m per joint
//   per frame (rounding of 1e-6 m and 1e-6 degree, accumulated along the chain).
// - Samples in an unfilled gap (Take::present == 0) repeat the joint's last present value
//   (its rest transform before the first), so the file never holds a NaN.
// - MOTION with "Frames: N" and "Frame Time: 1/fps" (10 significant digits).
//
// Joint names containing whitespace get '_' instead (BVH names are single tokens); an empty
// name becomes "joint<index>". Output is deterministic: the same take gives the same bytes.
#pragma once

#include <string>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// The BVH text of `take`. Throws InputError (naming take.source) when validate_take rejects
// the take.
std::string format_bvh(const Take& take);

// format_bvh written to `path` atomically (a temporary file in the same folder, then
// std::filesystem::rename). Throws InputError naming `path` when it cannot be written.
void write_bvh(const Take& take, const std::string& path);

}  // namespace labanseg
