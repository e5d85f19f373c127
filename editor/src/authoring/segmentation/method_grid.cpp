// grid: the floor of back-to-back segments of one length (docs/baselines.md).
#include <cmath>

#include "baseline_methods.h"
#include "per_limb_method.h"

namespace labanseg {

namespace {

class GridMethod final : public SegmentationMethod {
 public:
  std::string name() const override { return "grid"; }
  std::string description() const override {
    return "floor: back-to-back segments of one tuned length from a tuned offset (reads no motion)";
  }
  // Defaults: the method tuned on all four tuned sources of docs/benchmark.md (its "all" fold).
  std::vector<ParamSpec> params() const override {
    return {
        {"length_s", 5.3, 0.3, 10.0, 0.5, "s", "length of every segment"},
        {"offset_s", 0.0625, 0.0, 10.0, 0.25, "s", "start of the first segment"},
    };
  }

  std::vector<Segment> segment(const SegmentationInput& input,
                               const MethodParams& params) const override {
    const BodyTracks& tracks = require_tracks(input, name());
    const double length = param(params, "length_s");
    const double offset = param(params, "offset_s");
    const int n = tracks.frame_count();
    std::vector<Segment> out;
    for (int k = 0;; ++k) {
      const int a = static_cast<int>(std::lround((offset + k * length) * tracks.fps));
      const int b = static_cast<int>(std::lround((offset + (k + 1) * length) * tracks.fps));
      if (b > n - 1 || b <= a) break;
      Segment s;
      s.start_frame30 = a;
      s.end_frame30 = b;
      s.confidence = 0.5;
      out.push_back(s);
    }
    return out;
  }

  // Its own segments, all with the same score: a constant score carries no information
  // (pair AUC exactly 0.5 by the tie rule).
  std::vector<ScoredPair> candidate_pairs(const SegmentationInput& input,
                                          const MethodParams& params) const override {
    std::vector<ScoredPair> out;
    for (const Segment& s : segment(input, params))
      out.push_back({s.start_frame30, s.end_frame30, 0.0});
    return out;
  }
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_grid_method() {
  return std::make_unique<GridMethod>();
}

}  // namespace labanseg
