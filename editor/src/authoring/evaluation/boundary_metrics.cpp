#include "labanseg/authoring/evaluation/boundary_metrics.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

namespace {

constexpr double kSlack_s = 1e-9;

bool near_any(double t, const std::vector<double>& others, double tolerance_s) {
  for (double o : others) {
    if (std::fabs(t - o) <= tolerance_s + kSlack_s) return true;
  }
  return false;
}

}  // namespace

std::vector<double> span_boundaries(const std::vector<TimeSpan>& spans, double duration_s,
                                    double tolerance_s, double merge_within_s) {
  std::vector<double> all;
  all.reserve(spans.size() * 2);
  for (const TimeSpan& s : spans) {
    all.push_back(s.start_s);
    all.push_back(s.end_s);
  }
  std::sort(all.begin(), all.end());
  std::vector<double> merged;
  std::size_t i = 0;
  while (i < all.size()) {
    // A run of boundaries each within merge_within_s of the previous one becomes its mean.
    std::size_t j = i + 1;
    double sum = all[i];
    while (j < all.size() && all[j] - all[j - 1] < merge_within_s) sum += all[j++];
    merged.push_back(sum / static_cast<double>(j - i));
    i = j;
  }
  std::vector<double> out;
  for (double b : merged) {
    if (b <= tolerance_s + kSlack_s || b >= duration_s - tolerance_s - kSlack_s) continue;
    out.push_back(b);
  }
  return out;
}

BoundaryCounts score_boundaries(const std::vector<double>& truth,
                                const std::vector<double>& detected, double tolerance_s) {
  BoundaryCounts c;
  c.truth_boundaries = static_cast<int>(truth.size());
  c.detected_boundaries = static_cast<int>(detected.size());
  for (double t : truth) c.truth_recalled += near_any(t, detected, tolerance_s) ? 1 : 0;
  for (double d : detected) c.detected_near_truth += near_any(d, truth, tolerance_s) ? 1 : 0;
  return c;
}

}  // namespace labanseg
