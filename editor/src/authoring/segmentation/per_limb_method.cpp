#include "per_limb_method.h"

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/segment_merge.h"

namespace labanseg {

const BodyTracks& require_tracks(const SegmentationInput& input, const std::string& method) {
  if (input.tracks == nullptr) throw InputError("method " + method + ": no body tracks given");
  return *input.tracks;
}

ParamSpec max_length_cap(const char* help) {
  ParamSpec cap{"max_length_s", 10.0, 1.0, 60.0, 1.0, "s", help};
  cap.tuned = false;
  return cap;
}

double param(const MethodParams& params, const std::string& name) {
  const auto it = params.find(name);
  if (it == params.end()) throw InputError("missing method parameter " + name);
  return it->second;
}

std::vector<ParamSpec> PerLimbMethod::params() const {
  std::vector<ParamSpec> specs = limb_params();
  ParamSpec limbs{"limbs",
                  2.0,
                  2.0,
                  4.0,
                  2.0,
                  "limbs",
                  "2 = both arms (the paper's adjustment), 4 = arms and legs (whole body)"};
  limbs.tuned = false;
  specs.push_back(limbs);
  ParamSpec arm{
      "arm", 0.0, 0.0, 2.0, 1.0, "0|1|2", "0 = both arms, 1 = right arm only, 2 = left arm only"};
  arm.tuned = false;
  specs.push_back(arm);
  specs.push_back(
      {"merge_threshold_s", merge_threshold_default(), 0.0, 1.5, 0.1, "s",
       "segments of two limbs whose both boundaries are this close become their average"});
  return specs;
}

std::vector<LimbInput> PerLimbMethod::limb_inputs(const SegmentationInput& input,
                                                  const MethodParams& params) const {
  const BodyTracks& tracks = require_tracks(input, name());
  std::vector<LimbInput> out;
  int index = 0;
  for (Limb limb : selected_limbs(tracks, param(params, "limbs"), param(params, "arm"))) {
    LimbInput li;
    li.limb = limb;
    li.limb_index = index++;
    li.tracks = &tracks;
    li.frames = limb_frames(tracks, limb);
    li.fps = tracks.fps;
    li.input = &input;
    out.push_back(std::move(li));
  }
  return out;
}

std::vector<Segment> PerLimbMethod::segment(const SegmentationInput& input,
                                            const MethodParams& params) const {
  std::vector<std::vector<Segment>> per_limb;
  double fps = 30.0;
  for (const LimbInput& li : limb_inputs(input, params)) {
    std::vector<Segment> segs = segment_limb(li, params);
    for (Segment& s : segs) s.limb = limb_name(li.limb);
    per_limb.push_back(std::move(segs));
    fps = li.fps;
  }
  return merge_limb_segments(per_limb, param(params, "merge_threshold_s"), fps);
}

std::vector<ScoredPair> PerLimbMethod::candidate_pairs(const SegmentationInput& input,
                                                       const MethodParams& params) const {
  std::vector<ScoredPair> all;
  for (const LimbInput& li : limb_inputs(input, params)) {
    std::vector<ScoredPair> pairs = candidate_pairs_limb(li, params);
    all.insert(all.end(), pairs.begin(), pairs.end());
  }
  return all;
}

}  // namespace labanseg
