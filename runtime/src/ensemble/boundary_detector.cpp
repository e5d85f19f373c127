#include "labanseg/runtime/boundary_detector.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

void start_end_scores(const SegmentBand& band, Span<float> start_score, Span<float> end_score) {
  const int n = band.frames();
  std::vector<double> end_sum(static_cast<std::size_t>(n), 0.0);
  std::vector<int> end_count(static_cast<std::size_t>(n), 0);
  for (int a = 0; a < n; ++a) {
    double sum = 0.0;
    int count = 0;
    for (int length = band.min_length(); length <= band.max_length(); ++length) {
      const int b = a + length - 1;
      if (b >= n) break;
      const float v = band.at(a, b);
      if (std::isnan(v)) continue;
      sum += v;
      ++count;
      end_sum[static_cast<std::size_t>(b)] += v;
      ++end_count[static_cast<std::size_t>(b)];
    }
    if (static_cast<std::size_t>(a) < start_score.size()) {
      start_score[static_cast<std::size_t>(a)] =
          count > 0 ? static_cast<float>(sum / count) : std::nanf("");
    }
  }
  for (int b = 0; b < n && static_cast<std::size_t>(b) < end_score.size(); ++b) {
    const int c = end_count[static_cast<std::size_t>(b)];
    end_score[static_cast<std::size_t>(b)] =
        c > 0 ? static_cast<float>(end_sum[static_cast<std::size_t>(b)] / c) : std::nanf("");
  }
}

int MinimaTracker::push(int index, float value) {
  // 1. The waiting candidate meets its right neighbour (a plateau keeps it waiting).
  if (has_candidate_ && value != candidate_value_) {
    has_candidate_ = false;
    if (value > candidate_value_) {
      // A minimum: the previous one is decided (it would have been confirmed already had the
      // score risen enough before this one), and this one starts waiting for its rise.
      has_pending_ = true;
      pending_confirmed_ = false;
      pending_index_ = candidate_index_;
      pending_value_ = pending_peak_ = candidate_value_;
    }
  }
  // 2. Lower than the left neighbour (or the first sample): a new candidate.
  if (samples_ == 0 || value < previous_) {
    has_candidate_ = true;
    candidate_index_ = index;
    candidate_value_ = value;
  }
  previous_ = value;
  ++samples_;
  // 3. The rise after the pending minimum.
  if (has_pending_ && !pending_confirmed_) {
    pending_peak_ = std::max(pending_peak_, value);
    if (pending_peak_ - pending_value_ > rise_threshold_) {
      pending_confirmed_ = true;
      return pending_index_;
    }
  }
  return -1;
}

int MinimaTracker::finish() {
  // A candidate still waiting has no right neighbour: a minimum (when the score has more than
  // one sample) with nothing after it, kept only for a negative threshold.
  if (has_candidate_ && samples_ > 1) {
    has_candidate_ = false;
    has_pending_ = true;
    pending_confirmed_ = false;
    pending_index_ = candidate_index_;
    pending_value_ = pending_peak_ = candidate_value_;
    if (pending_peak_ - pending_value_ > rise_threshold_) {
      pending_confirmed_ = true;
      return pending_index_;
    }
  }
  return -1;
}

std::vector<int> significant_minima(Span<const float> score, float rise_threshold) {
  MinimaTracker tracker(rise_threshold);
  std::vector<int> kept;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (!std::isfinite(score[i])) continue;
    const int m = tracker.push(static_cast<int>(i), score[i]);
    if (m >= 0) kept.push_back(m);
  }
  const int last = tracker.finish();
  if (last >= 0) kept.push_back(last);
  return kept;
}

std::vector<FrameSpan> pair_boundaries(const SegmentBand& band, const std::vector<int>& starts,
                                       const std::vector<int>& ends) {
  std::vector<FrameSpan> spans;
  for (int a : starts) {
    const auto it = std::lower_bound(ends.begin(), ends.end(), a + band.min_length() - 1);
    if (it == ends.end() || *it - a + 1 > band.max_length()) continue;
    spans.push_back(FrameSpan{a, *it, band.at(a, *it)});
  }
  return spans;
}

std::vector<FrameSpan> detect_segments(const SegmentBand& band, const BoundaryParams& params) {
  const std::size_t n = static_cast<std::size_t>(band.frames());
  std::vector<float> start(n), end(n), start_smooth(n), end_smooth(n);
  start_end_scores(band, Span<float>(start), Span<float>(end));
  gaussian_smooth(Span<const float>(start), params.sigma_frames, Span<float>(start_smooth));
  gaussian_smooth(Span<const float>(end), params.sigma_frames, Span<float>(end_smooth));
  const std::vector<int> starts = significant_minima(Span<const float>(start_smooth), params.rise_threshold);
  const std::vector<int> ends = significant_minima(Span<const float>(end_smooth), params.rise_threshold);
  return pair_boundaries(band, starts, ends);
}

}  // namespace labanseg
