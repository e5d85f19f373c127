// kcs: kinematic centroid segmentation (Jenkins & Mataric 2003, 2004), in-line, per limb,
// limbs merged, 300-frame cap (paper 5.1). Definition and parameters: docs/baselines.md.
#include <algorithm>
#include <cmath>

#include "baseline_methods.h"
#include "per_limb_method.h"

namespace labanseg {

namespace {

Vec3f centroid(const LimbFrame& f) {
  return (f.proximal + f.middle + f.distal) * (1.f / 3.f);
}

class KcsMethod final : public PerLimbMethod {
 public:
  std::string name() const override { return "kcs"; }
  std::string description() const override {
    return "kinematic centroid segmentation: in-line, a segment ends at the first local maximum of "
           "the limb centroid's distance from where the segment began (Jenkins & Mataric 2003)";
  }

 protected:
  double merge_threshold_default() const override { return 0.6; }
  // Defaults: the method tuned on all four tuned sources of docs/benchmark.md (its "all" fold).
  std::vector<ParamSpec> limb_params() const override {
    return {
        {"min_swing", 2.0, 0.02, 5.0, 0.25, "body units",
         "a local maximum ends a segment only when the centroid is this far from the start"},
        {"window_s", 0.2, 0.0, 1.0, 0.1, "s",
         "a local maximum must be the largest distance within this much time either side"},
        max_length_cap(
            "no end within this of the start: the start moves one frame on (300 frames at 30 Hz)"),
    };
  }

  std::vector<Segment> segment_limb(const LimbInput& limb,
                                    const MethodParams& params) const override {
    const int n = static_cast<int>(limb.frames.size());
    const double min_swing = param(params, "min_swing");
    const int window = static_cast<int>(std::lround(param(params, "window_s") * limb.fps));
    const int cap =
        std::max(2, static_cast<int>(std::lround(param(params, "max_length_s") * limb.fps)));
    std::vector<Vec3f> c(static_cast<std::size_t>(n));
    for (int f = 0; f < n; ++f)
      c[static_cast<std::size_t>(f)] = centroid(limb.frames[static_cast<std::size_t>(f)]);

    std::vector<Segment> out;
    std::vector<double> d;
    int start = 0;
    while (start < n - 1) {
      const int last = std::min(n - 1, start + cap);  // furthest frame this segment may end on
      d.assign(static_cast<std::size_t>(last - start + 1), 0.0);
      for (int t = start; t <= last; ++t) {
        d[static_cast<std::size_t>(t - start)] = static_cast<double>(
            length(c[static_cast<std::size_t>(t)] - c[static_cast<std::size_t>(start)]));
      }
      int end = -1;
      for (int t = start + 1; t <= last && end < 0; ++t) {
        const double v = d[static_cast<std::size_t>(t - start)];
        if (v < min_swing) continue;
        // The window reaches past `last` only at the end of the take (the cap stops the
        // search; it does not truncate the window, so a rising distance at the cap is no peak).
        const int hi = std::min(n - 1, t + window);
        bool is_max = true;
        for (int u = std::max(start + 1, t - window); u <= hi && is_max; ++u) {
          const double du = u <= last
                                ? d[static_cast<std::size_t>(u - start)]
                                : static_cast<double>(length(c[static_cast<std::size_t>(u)] -
                                                             c[static_cast<std::size_t>(start)]));
          is_max = du <= v;
        }
        if (is_max) end = t;
      }
      if (end < 0) {
        ++start;  // paper 5.1: no end within the cap, restart one frame later
        continue;
      }
      Segment s;
      s.start_frame30 = start;
      s.end_frame30 = end;
      s.confidence = 0.5;  // KCS gives no confidence
      out.push_back(s);
      start = end;  // in-line: the next segment begins where this one ended
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_kcs_method() {
  return std::make_unique<KcsMethod>();
}

}  // namespace labanseg
