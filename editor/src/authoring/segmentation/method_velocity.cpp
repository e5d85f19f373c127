// velocity: hand speed minima (Osaki, Shimada & Uehara 2000; Shiratori, Nakazawa & Ikeuchi
// 2003), per limb, limbs merged. Definition and parameters: docs/baselines.md.
#include <algorithm>
#include <cmath>

#include "baseline_methods.h"
#include "per_limb_method.h"

namespace labanseg {

namespace {

// Pairs of speed minima further apart than this are not offered as candidates (the in-line
// baselines' 300-frame cap).
constexpr int kMaxPairFrames30 = 300;

double peak_between(const std::vector<double>& speed, int a, int b) {
  double peak = 0.0;
  for (int f = a; f <= b; ++f) peak = std::max(peak, speed[static_cast<std::size_t>(f)]);
  return peak;
}

class VelocityMethod final : public PerLimbMethod {
 public:
  std::string name() const override { return "velocity"; }
  std::string description() const override {
    return "hand speed local minima below a threshold are boundaries, segments kept when their "
           "peak speed exceeds another (Osaki et al. 2000; Shiratori et al. 2003)";
  }

 protected:
  double merge_threshold_default() const override { return 0.2; }
  // Defaults: the method tuned on all four tuned sources of docs/benchmark.md (its "all" fold).
  std::vector<ParamSpec> limb_params() const override {
    return {
        {"boundary_speed", 0.5, 0.0, 20.0, 0.5, "body units/s",
         "a local minimum of the end effector's speed is a boundary when the speed is below this"},
        {"peak_speed", 3.75, 0.0, 40.0, 1.0, "body units/s",
         "a segment between two boundaries is kept when its peak speed exceeds this"},
        {"smooth_s", 0.15, 0.0, 0.5, 0.05, "s",
         "standard deviation of the Gaussian smoothing the speed"},
    };
  }

  std::vector<Segment> segment_limb(const LimbInput& limb,
                                    const MethodParams& params) const override {
    const std::vector<double> speed =
        distal_speed(limb.frames, limb.fps, param(params, "smooth_s"));
    const double boundary_speed = param(params, "boundary_speed");
    const double peak_speed = param(params, "peak_speed");
    std::vector<int> boundaries;
    for (int m : local_minima(speed)) {
      if (speed[static_cast<std::size_t>(m)] < boundary_speed) boundaries.push_back(m);
    }
    std::vector<Segment> out;
    for (std::size_t k = 0; k + 1 < boundaries.size(); ++k) {
      const int a = boundaries[k], b = boundaries[k + 1];
      const double peak = peak_between(speed, a, b);
      if (!(peak > peak_speed)) continue;
      Segment s;
      s.start_frame30 = a;
      s.end_frame30 = b;
      // How far the peak rises above the higher boundary, as a share of the peak.
      const double floor =
          std::max(speed[static_cast<std::size_t>(a)], speed[static_cast<std::size_t>(b)]);
      s.confidence = peak > 0.0 ? std::clamp((peak - floor) / peak, 0.0, 1.0) : 0.0;
      out.push_back(s);
    }
    return out;
  }

  // Every pair of speed minima (thresholds ignored) at most 300 frames apart, scored by the
  // depth of the shallower boundary: peak speed between them minus the higher boundary speed.
  std::vector<ScoredPair> candidate_pairs_limb(const LimbInput& limb,
                                               const MethodParams& params) const override {
    const std::vector<double> speed =
        distal_speed(limb.frames, limb.fps, param(params, "smooth_s"));
    const std::vector<int> minima = local_minima(speed);
    std::vector<ScoredPair> out;
    for (std::size_t i = 0; i < minima.size(); ++i) {
      double peak = 0.0;
      int scanned = minima[i];
      for (std::size_t j = i + 1; j < minima.size() && minima[j] - minima[i] <= kMaxPairFrames30;
           ++j) {
        for (int f = scanned; f <= minima[j]; ++f)
          peak = std::max(peak, speed[static_cast<std::size_t>(f)]);
        scanned = minima[j];
        const double floor = std::max(speed[static_cast<std::size_t>(minima[i])],
                                      speed[static_cast<std::size_t>(minima[j])]);
        out.push_back({minima[i], minima[j], peak - floor});
      }
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_velocity_method() {
  return std::make_unique<VelocityMethod>();
}

}  // namespace labanseg
