// From candidate-segment scores to segments (paper 4.2, Fig. 5-6; DESIGN.md method step 9).
//
// Each frame's start score is the mean score of the segments starting there (its row), its end
// score the mean of the segments ending there (its column). Both are smoothed with a Gaussian,
// their local minima are boundary candidates, a minimum is dropped unless the score rises by
// more than `rise_threshold` after it (before the next minimum), and each start is paired with
// the closest later end that makes a segment in the length range. Frames are 30 Hz.
#pragma once

#include <vector>

#include "labanseg/runtime/segment_band.h"
#include "labanseg/runtime/smoothing.h"
#include "labanseg/runtime/span.h"

namespace labanseg {

struct BoundaryParams {
  float sigma_frames = 2.0f;     // Gaussian smoothing of the start/end scores (30 Hz frames)
  float rise_threshold = 0.0f;   // score units; 0 keeps every local minimum
};

struct FrameSpan {
  int first = 0;  // inclusive, 30 Hz frames
  int last = 0;   // inclusive
  float score = 0.f;  // the band's score of [first, last] (NaN if not evaluated)
};

// Row and column means over the evaluated (non-NaN) segments; NaN where none was evaluated.
void start_end_scores(const SegmentBand& band, Span<float> start_score, Span<float> end_score);

// The start/end scores are smoothed with smoothing.h's gaussian_smooth (float; NaN samples of a
// pruned search are skipped), the stream segmenter smooths them one sample at a time with its
// gaussian_kernel and gaussian_smooth_at.

// Local minima of `score` (NaN samples are skipped, so sparse scores from a pruned search
// work), keeping only those after which the score rises by more than `rise_threshold`.
std::vector<int> significant_minima(Span<const float> score, float rise_threshold);

// significant_minima() one sample at a time: the offline decoder feeds a whole score to it, the
// stream segmenter feeds samples as they become final. Fed the finite samples of a score in
// order, then finish(), it confirms exactly the minima significant_minima() returns, each as
// soon as the samples seen prove it: a minimum is confirmed by the first later sample that
// rises more than the threshold above it before the next minimum. No allocation.
class MinimaTracker {
 public:
  explicit MinimaTracker(float rise_threshold = 0.f) : rise_threshold_(rise_threshold) {}
  void reset() { *this = MinimaTracker(rise_threshold_); }

  // Feeds the next finite sample (`index` increasing, e.g. a 30 Hz frame). Returns the index of
  // the minimum this sample confirms, or -1 (a sample confirms at most one).
  int push(int index, float value);
  // The score ended after the last sample pushed: returns a minimum this confirms, or -1 (only
  // a negative threshold keeps a minimum at the very end).
  int finish();
  // Samples pushed since construction or reset().
  long long samples() const { return samples_; }
  // What is still undecided (the stream's low-latency mode reads it): the sample lower than its
  // left neighbour that waits for the next different sample, and the minimum that waits for
  // its rise; -1 when none.
  int waiting_index() const { return has_candidate_ ? candidate_index_ : -1; }
  int pending_index() const { return has_pending_ && !pending_confirmed_ ? pending_index_ : -1; }

 private:
  float rise_threshold_;
  long long samples_ = 0;
  float previous_ = 0.f;
  // A sample lower than its left neighbour, waiting for the next different value.
  bool has_candidate_ = false;
  int candidate_index_ = 0;
  float candidate_value_ = 0.f;
  // The latest minimum, waiting for a rise (peak = highest sample since it).
  bool has_pending_ = false;
  bool pending_confirmed_ = false;
  int pending_index_ = 0;
  float pending_value_ = 0.f, pending_peak_ = 0.f;
};

// Pairs each start with the closest later end such that the segment lies in the band's length
// range; a start with no such end is dropped.
std::vector<FrameSpan> pair_boundaries(const SegmentBand& band, const std::vector<int>& starts,
                                       const std::vector<int>& ends);

// The whole decoder: scores, smoothing, minima, pairing.
std::vector<FrameSpan> detect_segments(const SegmentBand& band, const BoundaryParams& params);

}  // namespace labanseg
