// The picture an animator looks at to judge a segmentation (paper Fig. 5-6): per limb the
// deviation heatmap over the valid band (dark = the classifiers agree), the start score (row
// means) and end score (column means) with their kept minima, then the segments of every limb,
// the merged result and the truth. Everything shares one time axis: the band is drawn sheared,
// x = segment start, y = segment length (the paper's D(a, b) square with the empty triangles
// cut away), so that on a long take the band stays readable and lines up with the timeline.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/segmentation/lma_segmenter.h"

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
  int max_width_px = 1900;                    // picture width limit; long takes are squeezed
  // What the band holds (legend and panel titles): the paper's deviation, or the `lma` pair
  // score rescaled so that 0 is the best candidate. Low is dark either way.
  std::string band_quantity = "deviation";
};

// Writes the picture as a PNG; throws InputError when it cannot be written or has no limb.
void write_segmentation_png(const std::string& path, const SegmentationPicture& picture);

}  // namespace labanseg
