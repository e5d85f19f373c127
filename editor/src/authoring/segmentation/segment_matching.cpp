#include "labanseg/authoring/segmentation/segment_matching.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace labanseg {

namespace {

constexpr double kSlack_s = 1e-9;

struct Candidate {
  double max_diff;
  double sum_diff;
  int manual;
  int automatic;
};

}  // namespace

bool spans_match(const TimeSpan& a, const TimeSpan& b, double tolerance_s) {
  return std::fabs(a.start_s - b.start_s) <= tolerance_s + kSlack_s &&
         std::fabs(a.end_s - b.end_s) <= tolerance_s + kSlack_s;
}

MatchResult match_segments(const std::vector<TimeSpan>& manual,
                           const std::vector<TimeSpan>& automatic, double tolerance_s) {
  std::vector<Candidate> candidates;
  for (std::size_t m = 0; m < manual.size(); ++m) {
    for (std::size_t a = 0; a < automatic.size(); ++a) {
      if (!spans_match(manual[m], automatic[a], tolerance_s)) continue;
      const double ds = std::fabs(manual[m].start_s - automatic[a].start_s);
      const double de = std::fabs(manual[m].end_s - automatic[a].end_s);
      candidates.push_back({std::max(ds, de), ds + de, static_cast<int>(m), static_cast<int>(a)});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.max_diff, x.sum_diff, x.manual, x.automatic) <
           std::tie(y.max_diff, y.sum_diff, y.manual, y.automatic);
  });
  std::vector<char> manual_used(manual.size(), 0), auto_used(automatic.size(), 0);
  MatchResult result;
  for (const Candidate& c : candidates) {
    if (manual_used[static_cast<std::size_t>(c.manual)] ||
        auto_used[static_cast<std::size_t>(c.automatic)]) {
      continue;
    }
    manual_used[static_cast<std::size_t>(c.manual)] = 1;
    auto_used[static_cast<std::size_t>(c.automatic)] = 1;
    result.pairs.emplace_back(c.manual, c.automatic);
  }
  result.counts.matched = static_cast<int>(result.pairs.size());
  result.counts.unmatched_manual = static_cast<int>(manual.size()) - result.counts.matched;
  result.counts.unmatched_auto = static_cast<int>(automatic.size()) - result.counts.matched;
  return result;
}

std::vector<TimeSpan> to_time_spans(const std::vector<Segment>& segments, double fps) {
  std::vector<TimeSpan> out;
  out.reserve(segments.size());
  for (const Segment& s : segments) out.push_back({s.start_frame30 / fps, s.end_frame30 / fps});
  return out;
}

}  // namespace labanseg
