// The picture an animator looks at to judge a segmentation (paper Fig. 5-6): per limb the
// deviation heatmap D(start, end) over the valid band (dark = the classifiers agree), the end
// score (column means) above it and the start score (row means) to its right with the kept
// minima, then the segments of every limb, the merged result and the truth on one time axis.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/lma_segmenter.h"

namespace labanseg {

struct TruthMark {
  int start_frame30 = 0, end_frame30 = 0;  // 30 Hz frames, inclusive
  std::string label;
};

struct SegmentationPicture {
  std::string title;
  std::vector<const LmaLimbAnalysis*> limbs;  // one heatmap panel each (at least one)
  std::vector<Segment> merged;                // the final segments
  std::vector<TruthMark> truth;               // optional
  int max_panel_px = 760;                     // a panel's heatmap side; long takes are binned
};

// Writes the picture as a PNG; throws InputError when it cannot be written or has no limb.
void write_segmentation_png(const std::string& path, const SegmentationPicture& picture);

}  // namespace labanseg
