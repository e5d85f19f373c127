// A global decoder for scored candidate segments (issue 6, "a global decoder"): the set of
// non-overlapping candidates with the largest total weight (weighted interval scheduling),
// against the paper's row/column-minima decoder (runtime/boundary_detector.h).
//
// Two candidates overlap when they share more than a boundary frame: [a, b] and [c, d] (30 Hz
// frames, inclusive, a <= b) are compatible when b <= c or d <= a — back-to-back motions share
// the speed minimum between them. Only candidates with a weight > 0 can be chosen.
#pragma once

#include <vector>

namespace labanseg {

struct WeightedInterval {
  int first = 0;  // 30 Hz frames, inclusive; first <= last
  int last = 0;
  double weight = 0.0;  // finite; <= 0 is never chosen
};

// Indices into `intervals` of a maximum-weight set of pairwise compatible intervals, ordered by
// `last` then `first`. O(n log n) time, O(n) memory. Deterministic: among optimal sets the one
// the dynamic programme reaches first (ties keep the set without the later-ending interval).
// Intervals with first > last or a non-finite weight are ignored.
//
// `commit_delay_frames` >= 0 decides as the stream does (issue 20, "decide locally"): frame by
// frame, the intervals ending there are added, and the best set's intervals ending
// `commit_delay_frames` or more before that frame are committed, never reconsidered (later
// ones must start at or after the last committed end). -1: the whole take's optimum.
std::vector<int> best_interval_set(const std::vector<WeightedInterval>& intervals, int commit_delay_frames = -1);

}  // namespace labanseg
