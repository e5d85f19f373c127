// Matching automatic segments against manual ones (paper 5.1, Eq. 3; DESIGN.md "Evaluation").
//
// Two segments match when both their start and their end lie within `tolerance_s` of each other
// (inclusive: a difference of exactly the tolerance matches; differences are compared with a
// 1e-9 s slack so that 0.5 s computed from frame numbers is not lost to rounding). Matching is
// one-to-one and greedy: every admissible (manual, automatic) pair is sorted by
//   1. the larger of its two boundary differences, then
//   2. the sum of its two boundary differences, then
//   3. the manual index, then the automatic index (a deterministic final tie-break),
// and taken in that order when neither side is matched yet. So when a segment could match
// several, the one with the smallest boundary difference wins.
#pragma once

#include <utility>
#include <vector>

#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

// A segment in seconds from the take's first frame; start and end are the times of the first
// and last frame (inclusive), so a 30 Hz segment [a, b] is [a / 30, b / 30].
struct TimeSpan {
  double start_s = 0.0;
  double end_s = 0.0;
};

struct MatchCounts {
  int matched = 0;           // TP
  int unmatched_manual = 0;  // FN
  int unmatched_auto = 0;    // FP

  // s = TP - (FP + FN) / 2 (paper Eq. 3).
  double similarity() const { return matched - 0.5 * (unmatched_manual + unmatched_auto); }
  MatchCounts& operator+=(const MatchCounts& o) {
    matched += o.matched;
    unmatched_manual += o.unmatched_manual;
    unmatched_auto += o.unmatched_auto;
    return *this;
  }
};

struct MatchResult {
  MatchCounts counts;
  std::vector<std::pair<int, int>> pairs;  // (manual index, automatic index), in match order
};

// True when both boundaries are within `tolerance_s` (inclusive, see above).
bool spans_match(const TimeSpan& a, const TimeSpan& b, double tolerance_s);

// One-to-one greedy matching (see above). Either side may be empty.
MatchResult match_segments(const std::vector<TimeSpan>& manual,
                           const std::vector<TimeSpan>& automatic, double tolerance_s);

// Segments at `fps` frames per second (30 for classifier frames) to seconds.
std::vector<TimeSpan> to_time_spans(const std::vector<Segment>& segments, double fps = 30.0);

}  // namespace labanseg
