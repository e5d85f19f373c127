#include "labanseg/authoring/segmentation/segment_merge.h"

#include <algorithm>
#include <cmath>

#include "labanseg/authoring/segmentation/segment_matching.h"

namespace labanseg {

namespace {

struct Weighted {
  Segment segment;
  double weight = 1.0;  // limbs this segment stands for
  double start = 0.0;   // unrounded boundaries (30 Hz frames)
  double end = 0.0;
};

Weighted average(const Weighted& a, const Weighted& b) {
  Weighted m;
  const double w = a.weight + b.weight;
  m.weight = w;
  m.start = (a.start * a.weight + b.start * b.weight) / w;
  m.end = (a.end * a.weight + b.end * b.weight) / w;
  m.segment.limb = "both";
  m.segment.confidence = (a.segment.confidence * a.weight + b.segment.confidence * b.weight) / w;
  m.segment.has_effort = a.segment.has_effort && b.segment.has_effort;
  if (m.segment.has_effort) {
    for (std::size_t k = 0; k < m.segment.effort.size(); ++k) {
      m.segment.effort[k] =
          static_cast<float>((a.segment.effort[k] * a.weight + b.segment.effort[k] * b.weight) / w);
    }
  }
  return m;
}

std::vector<TimeSpan> spans_of(const std::vector<Weighted>& v, double fps) {
  std::vector<TimeSpan> out;
  out.reserve(v.size());
  for (const Weighted& w : v) out.push_back({w.start / fps, w.end / fps});
  return out;
}

}  // namespace

std::vector<Segment> merge_limb_segments(const std::vector<std::vector<Segment>>& per_limb,
                                         double merge_threshold_s, double fps) {
  std::vector<Weighted> acc;
  for (const std::vector<Segment>& limb : per_limb) {
    std::vector<Weighted> next;
    next.reserve(limb.size());
    for (const Segment& s : limb)
      next.push_back({s, 1.0, double(s.start_frame30), double(s.end_frame30)});
    if (acc.empty()) {
      acc = std::move(next);
      continue;
    }
    const MatchResult m =
        match_segments(spans_of(acc, fps), spans_of(next, fps), merge_threshold_s);
    std::vector<char> acc_used(acc.size(), 0), next_used(next.size(), 0);
    std::vector<Weighted> merged;
    for (const auto& [i, j] : m.pairs) {
      merged.push_back(
          average(acc[static_cast<std::size_t>(i)], next[static_cast<std::size_t>(j)]));
      acc_used[static_cast<std::size_t>(i)] = 1;
      next_used[static_cast<std::size_t>(j)] = 1;
    }
    for (std::size_t i = 0; i < acc.size(); ++i) {
      if (!acc_used[i]) merged.push_back(acc[i]);
    }
    for (std::size_t j = 0; j < next.size(); ++j) {
      if (!next_used[j]) merged.push_back(next[j]);
    }
    acc = std::move(merged);
  }
  std::vector<Segment> out;
  out.reserve(acc.size());
  for (Weighted& w : acc) {
    w.segment.start_frame30 = static_cast<int>(std::lround(w.start));
    w.segment.end_frame30 = static_cast<int>(std::lround(w.end));
    out.push_back(w.segment);
  }
  std::stable_sort(out.begin(), out.end(), [](const Segment& a, const Segment& b) {
    return a.start_frame30 != b.start_frame30 ? a.start_frame30 < b.start_frame30
                                              : a.end_frame30 < b.end_frame30;
  });
  return out;
}

}  // namespace labanseg
