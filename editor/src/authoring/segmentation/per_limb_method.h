// A segmentation method that segments each limb on its own and merges the limbs
// (paper 5.1 adjustments: arm data only, each arm segmented, arms merged). Private to the
// authoring library; the methods derive from it in method_*.cpp.
#pragma once

#include <vector>

#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

// What a per-limb method reads for one limb.
struct LimbInput {
  Limb limb = Limb::kRightArm;
  int limb_index = 0;  // position in the selected limbs (0 = right arm)
  const BodyTracks* tracks = nullptr;
  std::vector<LimbFrame> frames;  // limb_frames(): body frame, gaps held
  double fps = 30.0;
  const SegmentationInput* input = nullptr;  // the whole input (take, tracks, Effort model)
};

class PerLimbMethod : public SegmentationMethod {
 public:
  // The method's own parameters, then `limbs` (2 or 4, not tuned) and `merge_threshold_s`.
  std::vector<ParamSpec> params() const final;
  // segment_limb() for every selected limb, labelled with the limb, then merge_limb_segments().
  std::vector<Segment> segment(const SegmentationInput& input,
                               const MethodParams& params) const final;
  // candidate_pairs_limb() of every selected limb, concatenated.
  std::vector<ScoredPair> candidate_pairs(const SegmentationInput& input,
                                          const MethodParams& params) const final;

 protected:
  virtual std::vector<ParamSpec> limb_params() const = 0;
  // The default of the shared merge_threshold_s (s): each method's own (docs/benchmark.md).
  virtual double merge_threshold_default() const { return 0.3; }
  // Segments of one limb, ordered by start (30 Hz frames).
  virtual std::vector<Segment> segment_limb(const LimbInput& limb,
                                            const MethodParams& params) const = 0;
  virtual std::vector<ScoredPair> candidate_pairs_limb(const LimbInput& /*limb*/,
                                                       const MethodParams& /*params*/) const {
    return {};
  }

 private:
  std::vector<LimbInput> limb_inputs(const SegmentationInput& input,
                                     const MethodParams& params) const;
};

// The in-line baselines' length cap (paper 5.1: 300 frames at 30 Hz): `max_length_s`, 10 s by
// default, 1-60 s in 1 s steps, never tuned. `help` says what the cap does in the method.
ParamSpec max_length_cap(const char* help);

// The tracks of `input`; throws InputError when there are none.
const BodyTracks& require_tracks(const SegmentationInput& input, const std::string& method);
// params.at(name) with an InputError naming the method when the parameter is missing.
double param(const MethodParams& params, const std::string& name);

}  // namespace labanseg
