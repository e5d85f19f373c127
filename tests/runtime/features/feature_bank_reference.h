// A plain reference for FeatureBank: every feature recomputed from its definition in
// feature_bank.h by direct loops over the frames of the range, with no prefix sums, tables
// or algebraic expansions. Slow (O(range) per feature, signals recomputed per frame) and
// deliberately written apart from the runtime's code. Used by the runtime and authoring tests.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "labanseg/runtime/feature_bank.h"

namespace labanseg::test {

struct D3 {
  double x = 0, y = 0, z = 0;
};
inline D3 operator+(D3 a, D3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline D3 operator-(D3 a, D3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline D3 operator*(D3 a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline double dot(D3 a, D3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline D3 cross(D3 a, D3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(D3 a) {
  return std::sqrt(dot(a, a));
}
inline double component(D3 a, int c) {
  return c == 0 ? a.x : (c == 1 ? a.y : a.z);
}

class FeatureBankReference {
 public:
  // `track` must be finite (the reference does not repair frames).
  explicit FeatureBankReference(std::vector<LimbFrame> track) : track_(std::move(track)) {}

  // Feature `spec` over track frames [first, last]; frames outside the track hold the
  // first/last frame (so any padding is implied).
  double value(const FeatureSpec& spec, int first, int last) const {
    const int L = last - first;
    // The frames and weights of the range.
    std::vector<double> w, s;
    const D3 p0 = point(spec.point, first);
    const D3 chord = point(spec.point, last) - p0;
    double result_max = -1e300, result_min = 1e300;
    double sum_w = 0, sum_ws = 0;
    for (int t = first; t <= last; ++t) {
      const double u = double(t - first) / L;
      const double wt = weight(spec.weighting, u, L);
      const double v = signal(spec, t, p0, chord);
      w.push_back(wt);
      s.push_back(v);
      sum_w += wt;
      sum_ws += wt * v;
      if (wt >= 0.5) {  // max and min read the frames weighted at least 0.5
        result_max = std::max(result_max, v);
        result_min = std::min(result_min, v);
      }
    }
    if (spec.signal == FeatureSignal::kDisplacement &&
        spec.component == FeatureComponent::kMagnitude) {
      return result_max;  // max |d|
    }
    if (spec.signal == FeatureSignal::kPathDeviation &&
        spec.component == FeatureComponent::kValue) {
      return result_max;  // max distance from the chord
    }
    const double mean = sum_ws / sum_w;
    switch (spec.reduction) {
      case FeatureReduction::kMean:
        return mean;
      case FeatureReduction::kSum:
        return sum_ws / 30.0;
      case FeatureReduction::kStd: {
        double acc = 0;
        for (std::size_t i = 0; i < s.size(); ++i) acc += w[i] * (s[i] - mean) * (s[i] - mean);
        return std::sqrt(acc / sum_w);
      }
      case FeatureReduction::kMax:
        return result_max;
      case FeatureReduction::kMin:
        return result_min;
      default:
        return 0.0;
    }
  }

  int frame_count() const { return int(track_.size()); }

 private:
  // Weight of normalised time u; the middle weighting of a 2-frame range is all zeros, so the
  // bank falls back to uniform there.
  static double weight(FeatureWeighting w, double u, int L) {
    switch (w) {
      case FeatureWeighting::kUniform:
        return 1.0;
      case FeatureWeighting::kFalling:
        return 1.0 - u;
      case FeatureWeighting::kRising:
        return u;
      case FeatureWeighting::kMiddle:
        return L == 1 ? 1.0 : 1.0 - std::fabs(2.0 * u - 1.0);
      case FeatureWeighting::kEdges:
        return std::fabs(2.0 * u - 1.0);
      default:
        return 0.0;
    }
  }

  const LimbFrame& frame(int t) const {
    const int n = int(track_.size());
    return track_[std::size_t(t < 0 ? 0 : (t >= n ? n - 1 : t))];
  }
  static D3 d3(Vec3f v) { return {v.x, v.y, v.z}; }

  D3 point(FeaturePoint p, int t) const {
    const LimbFrame& f = frame(t);
    switch (p) {
      case FeaturePoint::kProximal:
        return d3(f.proximal);
      case FeaturePoint::kMiddle:
        return d3(f.middle);
      case FeaturePoint::kDistal:
        return d3(f.distal);
      case FeaturePoint::kHead:
        return d3(f.head);
      case FeaturePoint::kPelvis:
        return d3(f.pelvis);
      case FeaturePoint::kUpperBone:
        return d3(f.middle) - d3(f.proximal);
      case FeaturePoint::kLowerBone:
        return d3(f.distal) - d3(f.middle);
      case FeaturePoint::kReach:
        return d3(f.distal) - d3(f.proximal);
      default:
        return {};
    }
  }
  // k-th time derivative (k = 0..3) of point p at frame t, central differences at 30 Hz.
  D3 derivative(FeaturePoint p, int t, int k) const {
    const double h = 1.0 / 30.0;
    switch (k) {
      case 0:
        return point(p, t);
      case 1:
        return (point(p, t + 1) - point(p, t - 1)) * (1.0 / (2 * h));
      case 2:
        return (point(p, t + 1) - point(p, t) * 2.0 + point(p, t - 1)) * (1.0 / (h * h));
      default:
        return (point(p, t + 2) - point(p, t + 1) * 2.0 + point(p, t - 1) * 2.0 - point(p, t - 2)) *
               (1.0 / (2 * h * h * h));
    }
  }
  double elbow_angle(int t) const {
    const D3 a = point(FeaturePoint::kProximal, t) - point(FeaturePoint::kMiddle, t);
    const D3 b = point(FeaturePoint::kDistal, t) - point(FeaturePoint::kMiddle, t);
    return std::atan2(norm(cross(a, b)), dot(a, b));
  }
  double reach_length(int t) const { return norm(point(FeaturePoint::kReach, t)); }

  double signal(const FeatureSpec& spec, int t, D3 p0, D3 chord) const {
    const FeaturePoint p = spec.point;
    const int c = int(spec.component);
    auto vec = [&](D3 v) {
      return spec.component == FeatureComponent::kMagnitude ? norm(v) : component(v, c);
    };
    switch (spec.signal) {
      case FeatureSignal::kPosition:
        return vec(derivative(p, t, 0));
      case FeatureSignal::kVelocity:
        return vec(derivative(p, t, 1));
      case FeatureSignal::kAcceleration:
        return vec(derivative(p, t, 2));
      case FeatureSignal::kJerk:
        return vec(derivative(p, t, 3));
      case FeatureSignal::kCurvature: {
        const D3 v = derivative(p, t, 1), a = derivative(p, t, 2);
        return norm(cross(v, a)) / std::pow(dot(v, v) + 0.25, 1.5);
      }
      case FeatureSignal::kKinetic: {
        const D3 v = derivative(p, t, 1);
        return dot(v, v);
      }
      case FeatureSignal::kDisplacement: {
        const D3 d = point(p, t) - p0;
        if (spec.component == FeatureComponent::kSquared) return dot(d, d);
        return vec(d);
      }
      case FeatureSignal::kPathDeviation: {
        const D3 d = point(p, t) - p0;
        D3 off = d;
        if (dot(chord, chord) > 1e-12) {
          const D3 e = chord * (1.0 / norm(chord));
          off = d - e * dot(d, e);
        }
        return spec.component == FeatureComponent::kSquared ? dot(off, off) : norm(off);
      }
      case FeatureSignal::kMiddleAngle:
        return elbow_angle(t);
      case FeatureSignal::kMiddleAngularVelocity:
        return (elbow_angle(t + 1) - elbow_angle(t - 1)) * 15.0;
      case FeatureSignal::kMiddleAngularAcceleration:
        return (elbow_angle(t + 1) - 2 * elbow_angle(t) + elbow_angle(t - 1)) * 900.0;
      case FeatureSignal::kExtensionVelocity:
        return (reach_length(t + 1) - reach_length(t - 1)) * 15.0;
      case FeatureSignal::kDistalAngularSpeed: {
        const D3 r = point(FeaturePoint::kReach, t);
        const D3 rv = derivative(FeaturePoint::kReach, t, 1);
        return norm(cross(r, rv)) / dot(r, r);
      }
      case FeatureSignal::kReachElevation: {
        const D3 r = point(FeaturePoint::kReach, t);
        return std::atan2(r.y, std::sqrt(r.x * r.x + r.z * r.z));
      }
      case FeatureSignal::kDistalHeadDistance:
        return norm(point(FeaturePoint::kDistal, t) - point(FeaturePoint::kHead, t));
      case FeatureSignal::kDistalPelvisDistance:
        return norm(point(FeaturePoint::kDistal, t) - point(FeaturePoint::kPelvis, t));
      default:
        return 0.0;
    }
  }

  std::vector<LimbFrame> track_;
};

// Result of comparing a prepared bank with the reference over some ranges.
struct ReferenceComparison {
  int compared = 0;
  int failures = 0;
  double worst_relative = 0.0;  // |bank - ref| / max(|ref|, floor) at the worst feature
  std::string worst;            // "name [first, last]: bank vs ref"
  std::string failed;           // the first few failures, one per line
};

// Compares every feature over every range. A feature passes when |bank - ref| <=
// rel_tol * max(|ref|, 1e-3 * scale), where scale is the largest |ref| of that feature over all
// the ranges (values near zero are judged against the feature's own magnitude); a std passes
// when its square (the variance) passes the same test against the squared floor.
inline ReferenceComparison compare_with_reference(const FeatureBank& bank,
                                                  const FeatureBankReference& ref,
                                                  const std::vector<std::pair<int, int>>& ranges,
                                                  double rel_tol) {
  const int n = FeatureBank::feature_count();
  std::vector<std::vector<double>> refs(ranges.size(), std::vector<double>(std::size_t(n)));
  std::vector<std::vector<float>> got(ranges.size(), std::vector<float>(std::size_t(n)));
  std::vector<double> scale(std::size_t(n), 0.0);
  std::vector<FeatureSpec> specs;
  for (int i = 0; i < n; ++i) specs.push_back(FeatureBank::feature_spec(i));
  ReferenceComparison result;
  for (std::size_t r = 0; r < ranges.size(); ++r) {
    if (bank.evaluate(ranges[r].first, ranges[r].second, Span<float>(got[r])) != Status::kOk) {
      ++result.failures;
      result.worst = "evaluate refused [" + std::to_string(ranges[r].first) + ", " +
                     std::to_string(ranges[r].second) + "]";
      return result;
    }
    for (int i = 0; i < n; ++i) {
      const double v = ref.value(specs[std::size_t(i)], ranges[r].first, ranges[r].second);
      refs[r][std::size_t(i)] = v;
      scale[std::size_t(i)] = std::max(scale[std::size_t(i)], std::fabs(v));
    }
  }
  for (std::size_t r = 0; r < ranges.size(); ++r) {
    for (int i = 0; i < n; ++i) {
      const double want = refs[r][std::size_t(i)];
      const double have = got[r][std::size_t(i)];
      const double floor = std::max(std::fabs(want), 1e-3 * scale[std::size_t(i)]);
      double rel = floor > 0 ? std::fabs(have - want) / floor : std::fabs(have - want);
      if (specs[std::size_t(i)].reduction == FeatureReduction::kStd) {
        // The bank computes a variance (E[s^2] - E[s]^2); near zero its square root is
        // ill-conditioned, so a std is judged through its variance.
        rel = floor > 0 ? std::fabs(have * have - want * want) / (floor * floor) : rel;
      }
      ++result.compared;
      char line[256];
      std::snprintf(line, sizeof line, "%s [%d, %d]: bank %.9g vs reference %.9g (scale %.3g)",
                    FeatureBank::feature_name(i).c_str(), ranges[r].first, ranges[r].second, have,
                    want, scale[std::size_t(i)]);
      if (!(rel <= rel_tol) || !std::isfinite(have)) {
        if (++result.failures <= 20) result.failed += std::string(line) + "\n";
      }
      if (!(rel <= result.worst_relative)) {
        result.worst_relative = rel;
        result.worst = line;
      }
    }
  }
  return result;
}

}  // namespace labanseg::test
