// One take through the product's main job, from its file to its segments file (and heatmap):
// load, roles, 30 Hz body tracks, the method, long gaps. `labanseg segment` runs it for one
// take and `labanseg batch` for many, so both give the same segments for the same input.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/authoring/segmentation/segments_file.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/shift_ensemble.h"

namespace labanseg {

struct TakeSegmentationRequest {
  std::string take_path;
  LoadOptions load;              // asf_path, roles_path (a role-map file; empty: detected)
  std::string method = "lma";    // a name of method_names()
  MethodParams params;           // resolved (resolve_params) for `method`
  const EffortModel* effort_model = nullptr;  // required by the lma methods, else unused
  int threads = 1;               // the method's worker threads
};

struct TakeSegmentation {
  Take take;
  BodyTracks tracks;
  std::vector<CandidateSpan> gap_frames;  // long gaps as 30 Hz spans: no segment touches one
  std::vector<Segment> segments;          // 30 Hz, grouped into motion types (motion_types.h)
  SegmentsFile file;                      // the segments in native frames, as written
  // One line each a user should see (a long gap, segments dropped in it), without the path.
  std::vector<std::string> warnings;
};

// Runs the request. Throws InputError for a file that cannot be read, a take without the roles
// the method needs, one shorter than kMinSegmentFrames (0.67 s), an unknown method or an lma
// method without a model.
TakeSegmentation segment_take(const TakeSegmentationRequest& request);

// The take's heatmap PNG (segmentation_picture.h): each limb's band (lma's pair score, or
// lma-paper's deviation), the segments and, when `truth_csv` is not empty, the true spans.
// Throws InputError for a method without a band (not an lma method) or a file it cannot write.
void write_take_heatmap(const std::string& png_path, const TakeSegmentationRequest& request,
                        const TakeSegmentation& result, const std::string& truth_csv = "");

}  // namespace labanseg
