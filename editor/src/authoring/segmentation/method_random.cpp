// random: the floor of segments between randomly chosen hand-speed minima, per limb, limbs
// merged; seeded, so a seed always gives the same segments (docs/baselines.md).
#include <cmath>
#include <cstdint>
#include <random>

#include "baseline_methods.h"
#include "per_limb_method.h"

namespace labanseg {

namespace {

// Uniform in [0, 1) from the raw 64-bit output (std::mt19937_64's sequence is fixed by the
// standard; the standard distributions are not, so they are not used).
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

class RandomMethod final : public PerLimbMethod {
 public:
  std::string name() const override { return "random"; }
  std::string description() const override {
    return "floor: segments between hand-speed minima chosen at random (seeded)";
  }

 protected:
  double merge_threshold_default() const override { return 0.4; }
  // Defaults: the method tuned on all four tuned sources of docs/benchmark.md (its "all" fold).
  std::vector<ParamSpec> limb_params() const override {
    ParamSpec seed{"seed", 1.0, 0.0, 1e9, 1.0, "", "random seed (whole number)"};
    seed.tuned = false;
    ParamSpec smooth{"smooth_s",
                     0.1,
                     0.0,
                     0.5,
                     0.05,
                     "s",
                     "standard deviation of the Gaussian smoothing the speed"};
    smooth.tuned = false;
    return {
        {"keep_fraction", 0.02, 0.02, 1.0, 0.1, "fraction",
         "chance that a speed minimum is chosen as a boundary"},
        seed,
        smooth,
        max_length_cap("longer gaps between chosen minima give no segment"),
    };
  }

  std::vector<Segment> segment_limb(const LimbInput& limb,
                                    const MethodParams& params) const override {
    std::vector<Segment> out;
    for (const ScoredPair& p : draw(limb, params)) {
      Segment s;
      s.start_frame30 = p.start_frame30;
      s.end_frame30 = p.end_frame30;
      s.confidence = 0.5;
      out.push_back(s);
    }
    return out;
  }

  // Its own segments with random scores: no information (pair AUC about 0.5).
  std::vector<ScoredPair> candidate_pairs_limb(const LimbInput& limb,
                                               const MethodParams& params) const override {
    return draw(limb, params);
  }

 private:
  static std::vector<ScoredPair> draw(const LimbInput& limb, const MethodParams& params) {
    const std::vector<double> speed =
        distal_speed(limb.frames, limb.fps, param(params, "smooth_s"));
    const double keep = param(params, "keep_fraction");
    const int cap = static_cast<int>(std::lround(param(params, "max_length_s") * limb.fps));
    const auto seed = static_cast<std::uint64_t>(std::llround(param(params, "seed")));
    std::mt19937_64 rng(seed * 8u + static_cast<std::uint64_t>(limb.limb_index));
    std::vector<int> chosen;
    for (int m : local_minima(speed)) {
      if (unit(rng) < keep) chosen.push_back(m);
    }
    std::vector<ScoredPair> out;
    for (std::size_t k = 0; k + 1 < chosen.size(); ++k) {
      const double score = unit(rng);
      if (chosen[k + 1] - chosen[k] > cap) continue;
      out.push_back({chosen[k], chosen[k + 1], score});
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_random_method() {
  return std::make_unique<RandomMethod>();
}

}  // namespace labanseg
