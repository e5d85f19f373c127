// ASF skeleton + AMC motion reader: `:units` (length, angle deg/rad, mass), root order and
// axis, per-bone `axis` with its own order, `dof` subset and order, CMU length scale to metres.
//
// The take it returns (take.h conventions): joint 0 is "root", then one joint per ASF bone,
// depth-first in :hierarchy order, each at the START of its bone (lhumerus = shoulder, lwrist =
// wrist); every leaf bone also gets a joint "<bone>_end" at its end (head_end, ltoes_end,
// lfingers_end, ...). Lengths in metres by the CMU rule: metres = value / `length` * 0.0254
// (`length 0.45`: the file's lengths times 1/0.45 are inches). Local rotations are
// C * M * C^-1 (C from the bone's `axis`, M from its AMC values in `dof` order), so the rest
// pose has identity rotations. Bones missing from an AMC frame keep zero motion there.
#pragma once

#include <string>
#include <string_view>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// Parses an ASF and an AMC held in memory; the paths name them in errors.
// `amc_fps` is the AMC's frame rate (AMC files do not store it; CMU and HDM05 use 120).
// Frames are the AMC's frames in order (native rate, numbered consecutively in the file).
// Throws InputError "PATH:LINE: message" (one line) for anything malformed: unknown section or
// field, a bone the ASF lacks (in :hierarchy or the AMC), a wrong number of values on an AMC
// line, bad or non-finite numbers, non-consecutive frame numbers, an unfinished begin/end
// block, an empty file, more than 1000 bones or 10 million joint samples (frames x joints).
Take parse_asf_amc(std::string_view asf_text, const std::string& asf_path,
                   std::string_view amc_text, const std::string& amc_path, double amc_fps = 120.0);
// Reads both files (ASF up to 16 MiB, AMC up to 512 MiB) and parses them as above.
Take load_asf_amc(const std::string& asf_path, const std::string& amc_path, double amc_fps = 120.0);

}  // namespace labanseg
