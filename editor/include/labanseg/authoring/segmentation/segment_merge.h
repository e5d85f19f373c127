// Merging the segmentations of several limbs into one (paper 4.2, Fig. 6; DESIGN.md method
// step 9). Shared by every per-limb method: the baselines and the LMA methods.
//
// Segments of two limbs whose start and end are both within `merge_threshold_s` of each other
// become one segment at their average (limb "both"); the pairing is the evaluation's one-to-one
// greedy matching (segment_matching.h), so each segment merges with at most one other, the
// closest. Segments that do not pair are kept as they are. With more than two limbs the limbs
// are folded in order: limb k is merged into the result of limbs 0..k-1, and an averaged
// segment is weighted by how many limbs it already stands for.
#pragma once

#include <vector>

#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

// `per_limb[k]` are limb k's segments (30 Hz frames). Returns the merged segments ordered by
// start, then end. Confidence and Effort outputs (when every merged part has them) are
// averaged with the same weights as the boundaries; boundaries are rounded to whole frames.
std::vector<Segment> merge_limb_segments(const std::vector<std::vector<Segment>>& per_limb,
                                         double merge_threshold_s, double fps = 30.0);

}  // namespace labanseg
