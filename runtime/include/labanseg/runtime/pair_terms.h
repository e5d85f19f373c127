// The `lma` pair score's terms, one candidate at a time (issue 6, "a pair score that carries
// information"; issue 20, "the stream and `labanseg segment` share the scoring code"). The
// offline method (editor: authoring/segmentation/pair_score.h, method_lma.cpp) and the stream
// segmenter (stream_segmenter.h) both compute every term with these functions and standardise
// them with PairTermMoments; only where the inputs live differs (a take's vectors, a ring
// buffer), so the signals are read through an accessor: `speed(f)` returns the end effector's
// speed at 30 Hz frame f (body units/s), `frame(f)` the limb's body-frame pose. Header-only
// templates: no allocation, no exceptions.
//
// Terms of a candidate [a, b] (30 Hz frames, inclusive; higher = more likely a motion):
//   depth            log((peak + e) / (max(s_a, s_b) + e)), peak = max speed over [a, b]
//   single           -(prominence of the deepest interior speed valley) / (peak + e)
//   posture          -(mean distance of the limb's three joints between frames a and b)
//   effort_change    (C(a) + C(b)) / 2 - max C(m) over the boundaries strictly inside,
//                    C(m) = |E_before(m) - E_after(m)|_1 (Effort of the windows around m)
//   effort_contrast  (|E(a,b) - E_before(a)|_1 + |E(a,b) - E_after(b)|_1) / 2
//   label_agreement  share of the shift classifiers picking the mean's element (ensemble)
//   deviation        -D(a, b), the paper's Eq. 1
//   body_depth       depth over the whole body's speed (fastest end effector or pelvis travel)
//   length           -(ln(L / L0))^2, L0 the length prior's typical motion length
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/limb.h"

namespace labanseg {

enum class PairTerm {
  kDepth,
  kSingle,
  kPosture,
  kEffortChange,
  kEffortContrast,
  kLabelAgreement,
  kDeviation,
  kBodyDepth,
  kLength,
  kCount
};
constexpr int kPairTermCount = static_cast<int>(PairTerm::kCount);
using PairWeights = std::array<double, kPairTermCount>;

// "depth", "single", "posture", "effort_change", "effort_contrast", "label_agreement",
// "deviation", "body_depth", "length". Never null.
const char* pair_term_name(PairTerm term);

// The shipped `lma` weights (docs/benchmark.md, row lma_learned_weights, fold "all": a logistic
// regression of "the pair matches a truth span" on the standardised terms over the tuned
// sources' eligible pairs). The length term is off (its ablation lost held out).
PairWeights default_pair_weights();

constexpr double kSpeedEpsilon = 0.1;  // body units/s, keeps the speed ratios finite

template <typename Speed>
double peak_speed(const Speed& speed, int a, int b) {
  double peak = 0.0;
  for (int f = a; f <= b; ++f) peak = std::max(peak, static_cast<double>(speed(f)));
  return peak;
}

template <typename Speed>
double depth_term_of(const Speed& speed, int a, int b) {
  const double floor = std::max(static_cast<double>(speed(a)), static_cast<double>(speed(b)));
  return std::log((peak_speed(speed, a, b) + kSpeedEpsilon) / (floor + kSpeedEpsilon));
}

// An interior minimum m (speed(m) < speed(m - 1), <= speed(m + 1)) has prominence
// min(max over [a, m], max over [m, b]) - speed(m). Left of the first peak the left maximum is
// the smaller, right of it the right one: two passes, no scratch.
template <typename Speed>
double single_term_of(const Speed& speed, int a, int b) {
  if (b - a < 2) return 0.0;
  int top = a;
  double peak = speed(a);
  for (int f = a + 1; f <= b; ++f) {
    if (speed(f) > peak) peak = speed(f), top = f;
  }
  auto is_minimum = [&](int m) { return speed(m) < speed(m - 1) && speed(m) <= speed(m + 1); };
  double worst = 0.0;
  double left = speed(a);
  for (int m = a + 1; m < top && m < b; ++m) {
    left = std::max(left, static_cast<double>(speed(m)));
    if (is_minimum(m)) worst = std::max(worst, left - speed(m));
  }
  double right = speed(b);
  for (int m = b - 1; m > top && m > a; --m) {
    right = std::max(right, static_cast<double>(speed(m)));
    if (is_minimum(m)) worst = std::max(worst, right - speed(m));
  }
  return -worst / (peak + kSpeedEpsilon);
}

inline double posture_term_of(const LimbFrame& p, const LimbFrame& q) {
  return -(static_cast<double>(length(p.proximal - q.proximal)) + static_cast<double>(length(p.middle - q.middle)) +
           static_cast<double>(length(p.distal - q.distal))) /
         3.0;
}

inline double length_term_of(int a, int b, double typical_s) {
  const double r = std::log(((b - a + 1) / 30.0) / typical_s);
  return -r * r;
}

inline double effort_l1(const float* x, const float* y) {
  double d = 0.0;
  for (int e = 0; e < kEffortOutputCount; ++e) d += std::abs(static_cast<double>(x[e]) - static_cast<double>(y[e]));
  return d;
}

// C(m) from the Effort of the windows before and after a boundary (NaN when either is missing:
// its first output NaN).
inline double effort_change_point(const float* before, const float* after) {
  return std::isfinite(before[0]) && std::isfinite(after[0]) ? effort_l1(before, after) : std::nan("");
}

// effort_change from C(a), C(b) (NaN = unknown) and the largest known C strictly inside (0 when none).
inline double effort_change_term_of(double change_a, double change_b, double inside_max) {
  double across = 0.0;
  int known = 0;
  if (std::isfinite(change_a)) across += change_a, ++known;
  if (std::isfinite(change_b)) across += change_b, ++known;
  return (known > 0 ? across / known : 0.0) - inside_max;
}

// effort_contrast from the candidate's mean outputs and the windows before a and after b.
inline double effort_contrast_term_of(const float* segment, const float* before_a, const float* after_b) {
  double contrast = 0.0;
  int known = 0;
  if (std::isfinite(before_a[0])) contrast += effort_l1(segment, before_a), ++known;
  if (std::isfinite(after_b[0])) contrast += effort_l1(segment, after_b), ++known;
  return known > 0 ? contrast / known : 0.0;
}

// Mean and population spread of each term over the candidates added (Welford, double): the
// standardisation the score combines. Offline it is fed a take's candidates, then read; the
// stream reads it as candidates arrive (a running estimate of the same numbers).
class PairTermMoments {
 public:
  void add(const double* terms) {
    ++count_;
    const double n = static_cast<double>(count_);
    for (int t = 0; t < kPairTermCount; ++t) {
      const double delta = terms[t] - mean_[t];
      mean_[t] += delta / n;
      m2_[t] += delta * (terms[t] - mean_[t]);
    }
  }
  void clear() { *this = PairTermMoments(); }
  std::int64_t count() const { return count_; }
  double mean(int term) const { return mean_[term]; }
  double variance(int term) const { return count_ > 0 ? m2_[term] / static_cast<double>(count_) : 0.0; }
  // Both sets of candidates as one (Chan et al.'s pairwise update).
  void merge(const PairTermMoments& other) {
    if (other.count_ == 0) return;
    if (count_ == 0) {
      *this = other;
      return;
    }
    const double na = static_cast<double>(count_), nb = static_cast<double>(other.count_), n = na + nb;
    for (int t = 0; t < kPairTermCount; ++t) {
      const double delta = other.mean_[t] - mean_[t];
      mean_[t] += delta * nb / n;
      m2_[t] += other.m2_[t] + delta * delta * na * nb / n;
    }
    count_ += other.count_;
  }
  // The same mean and spread standing for `count` candidates (a prior's weight).
  PairTermMoments with_count(std::int64_t count) const {
    PairTermMoments out = *this;
    if (count_ == 0 || count <= 0) return PairTermMoments();
    const double k = static_cast<double>(count) / static_cast<double>(count_);
    for (double& m2 : out.m2_) m2 *= k;
    out.count_ = count;
    return out;
  }
  // (value - mean) / sd; 0 while the spread is ~0 (a constant term carries nothing).
  double z(int term, double value) const {
    if (count_ == 0) return 0.0;
    const double sd = std::sqrt(m2_[term] / static_cast<double>(count_));
    return sd > 1e-12 ? (value - mean_[term]) / sd : 0.0;
  }
  // The weighted sum of the z-scores (terms with weight 0 skipped).
  double score(const double* terms, const PairWeights& weights) const {
    double s = 0.0;
    for (int t = 0; t < kPairTermCount; ++t) {
      if (weights[static_cast<std::size_t>(t)] != 0.0) s += weights[static_cast<std::size_t>(t)] * z(t, terms[t]);
    }
    return s;
  }

 private:
  std::int64_t count_ = 0;
  double mean_[kPairTermCount] = {};
  double m2_[kPairTermCount] = {};
};

}  // namespace labanseg
