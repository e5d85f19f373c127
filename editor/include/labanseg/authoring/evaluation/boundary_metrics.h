// Behaviour-level scoring (DESIGN.md "Evaluation"): behaviour truth has long segments (4-9 s)
// that each hold many short motions, so it is scored by boundaries, apart from Eq. 3.
//
// A truth boundary is recalled when any detected boundary lies within the tolerance of it;
// precision is the share of detected boundaries that lie within the tolerance of some truth
// boundary. Boundaries are the starts and ends of the spans, sorted, with boundaries closer
// than `merge_within_s` collapsed into their mean (the end of one behaviour and the start of
// the next are one boundary; so are the shared boundaries of in-line methods). Boundaries
// within the tolerance of the take's first or last frame are dropped on both sides: the take's
// own ends say nothing about a method.
#pragma once

#include <vector>

#include "labanseg/authoring/segmentation/segment_matching.h"

namespace labanseg {

struct BoundaryCounts {
  int truth_boundaries = 0;
  int truth_recalled = 0;
  int detected_boundaries = 0;
  int detected_near_truth = 0;

  // Fractions in [0, 1]; 0 when the denominator is 0.
  double recall() const {
    return truth_boundaries ? double(truth_recalled) / truth_boundaries : 0.0;
  }
  double precision() const {
    return detected_boundaries ? double(detected_near_truth) / detected_boundaries : 0.0;
  }
  // Harmonic mean of recall and precision; 0 when both are 0.
  double f1() const {
    const double r = recall(), p = precision();
    return r + p > 0.0 ? 2.0 * r * p / (r + p) : 0.0;
  }
  BoundaryCounts& operator+=(const BoundaryCounts& o) {
    truth_boundaries += o.truth_boundaries;
    truth_recalled += o.truth_recalled;
    detected_boundaries += o.detected_boundaries;
    detected_near_truth += o.detected_near_truth;
    return *this;
  }
};

// Boundary times (seconds) of `spans` as described above, for a take lasting `duration_s`.
std::vector<double> span_boundaries(const std::vector<TimeSpan>& spans, double duration_s,
                                    double tolerance_s, double merge_within_s = 0.1);

// Counts for sorted or unsorted boundary times (seconds).
BoundaryCounts score_boundaries(const std::vector<double>& truth,
                                const std::vector<double>& detected, double tolerance_s);

}  // namespace labanseg
