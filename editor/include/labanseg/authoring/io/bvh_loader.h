// BVH reader: any channel order per joint, 6-channel non-root joints, End Site, several
// ROOTs, CRLF and tabs, numbers in scientific notation (parsed as double).
#pragma once

#include <string>
#include <string_view>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// Parses BVH text into a Take (format kBvh, Y up as in BVH). `path` names the source in errors
// and becomes Take::source.
//
// - Joints in file order (parents first); every ROOT is a root (parent -1). End Sites become
//   joints "<parent>_end" ("_end_2", ... for a second one) with no channels, so hand and foot
//   tips have positions. Joint::channels lists the channels in file order.
// - Local transform per native frame (the rule of Blender's BVH importer, checked against it by
//   tests/blender/bvh_fk_check.py): a joint's position channels, when it has any, are its local
//   translation and replace its OFFSET (root and non-root alike; a missing one counts as 0);
//   a joint without them is translated by its OFFSET. Fallback: a non-root joint whose position
//   channels are 0 on every frame while its OFFSET is not keeps the OFFSET (Take::notes says
//   so). Adding the channels to the OFFSET (three.js) doubles every bone of files such as
//   Bandai-Namco's, which write the OFFSET into every joint's position channels.
//   rotation = R(c1) * R(c2) * R(c3) for rotation channels c1 c2 c3 in file order (intrinsic
//   Euler angles, degrees in the file).
// - Units: the file does not say. A rest skeleton spreading more than 10 units along its widest
//   axis is read as centimetres (lengths * 0.01), otherwise as metres; Take::notes says which.
// - fps = 1 / Frame Time, snapped to the nearest whole rate when within 1e-4 of it
//   (0.03333334 s -> 30 fps).
// Throws InputError "PATH:LINE: what was expected / found" (one line) for an empty file, bytes
// that are not BVH, truncated or unbalanced hierarchies, unknown keywords, bad, NaN/inf or
// absurd (|v| > 1e9) numbers, more than 6 channels on a joint or 1000 joints, a `Frames:` count
// that disagrees with the data rows, a row with the wrong number of values, Frame Time not in
// [0.0001, inf) seconds, or more than 2^27 values / 2^24 joint samples in all.
Take parse_bvh(std::string_view text, const std::string& path);
// Reads the file at `path` and parses it as above (InputError also when it cannot be read).
Take load_bvh(const std::string& path);

}  // namespace labanseg
