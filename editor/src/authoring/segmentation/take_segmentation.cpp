#include "labanseg/authoring/segmentation/take_segmentation.h"

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/authoring/segmentation/motion_types.h"
#include "labanseg/authoring/segmentation/segmentation_picture.h"
#include "labanseg/authoring/segmentation/track_gaps.h"

namespace labanseg {

namespace {

SegmentationInput method_input(const TakeSegmentationRequest& request, const TakeSegmentation& result) {
  SegmentationInput input;
  input.take = &result.take;
  input.tracks = &result.tracks;
  input.threads = request.threads;
  if (method_needs_effort_model(request.method)) input.effort_model = request.effort_model;
  return input;
}

}  // namespace

TakeSegmentation segment_take(const TakeSegmentationRequest& request) {
  const std::unique_ptr<SegmentationMethod> method = make_method(request.method);
  if (!method) throw InputError("unknown method '" + request.method + "'");
  if (method_needs_effort_model(request.method) && request.effort_model == nullptr) {
    throw InputError("method " + request.method + " needs an Effort model");
  }
  TakeSegmentation result;
  result.take = load_take(request.take_path, request.load);
  const RoleMap roles = take_roles(result.take, request.load.roles_path);
  require_roles(result.take, roles, request.load.roles_path);
  result.tracks = make_body_tracks(result.take, roles);
  if (result.tracks.frame_count() < kMinSegmentFrames) {
    throw InputError::in_file(request.take_path, "the take lasts " + std::to_string(result.tracks.frame_count()) +
                                                     " frames at 30 Hz; segmenting needs at least " +
                                                     std::to_string(kMinSegmentFrames) + " (0.67 s)");
  }
  // Long gaps: named, and no segment may have a frame inside one (track_gaps.h).
  const std::vector<TrackGap> gaps = long_gaps(result.tracks);
  for (const TrackGap& g : gaps) result.warnings.push_back(describe_gap(g) + "; no segment spans it");
  result.gap_frames = gap_spans(gaps);
  result.segments = method->segment(method_input(request, result), request.params);
  const std::size_t dropped = drop_segments_in_gaps(result.segments, result.gap_frames);
  if (dropped > 0) {
    result.warnings.push_back(std::to_string(dropped) + " segment(s) with frames inside a long gap dropped");
  }
  assign_motion_types(result.tracks, result.segments);
  result.file = make_segments_file(request.take_path, result.tracks, request.method, request.params, result.segments);
  return result;
}

void write_take_heatmap(const std::string& png_path, const TakeSegmentationRequest& request,
                        const TakeSegmentation& result, const std::string& truth_csv) {
  if (!method_needs_effort_model(request.method)) {
    throw InputError::in_file(png_path, "a heatmap draws the deviation of the lma methods, not of " + request.method);
  }
  const SegmentationInput input = method_input(request, result);
  std::vector<LmaLimbAnalysis> analyses;
  if (request.method == "lma") {
    analyses = lma_scored_analyses(input, request.params);  // the band holds lma's pair score
  } else {
    LmaOptions options = lma_options(request.params, input.threads);
    options.gaps = result.gap_frames;
    for (Limb limb : selected_limbs(result.tracks, request.params.at("limbs"), request.params.at("arm"))) {
      analyses.push_back(analyse_limb_lma(*request.effort_model, limb_frames(result.tracks, limb), limb, options));
    }
  }
  const auto dense = request.params.find("dense");
  const bool is_dense = dense != request.params.end() && dense->second != 0.0;
  SegmentationPicture picture;
  picture.title = request.take_path + "  (" + request.method + ", " + (is_dense ? "dense" : "pruned") + ")";
  for (const LmaLimbAnalysis& a : analyses) picture.limbs.push_back(&a);
  picture.merged = result.segments;
  if (request.method == "lma") picture.band_quantity = "pair score (0 = best)";
  if (!truth_csv.empty()) {
    for (const TruthSpan& t : read_truth_csv(truth_csv, result.take.fps)) {
      picture.truth.push_back(TruthMark{static_cast<int>(t.start_s * result.tracks.fps + 0.5),
                                        static_cast<int>(t.end_s * result.tracks.fps + 0.5), t.label});
    }
  }
  write_segmentation_png(png_path, picture);
}

}  // namespace labanseg
