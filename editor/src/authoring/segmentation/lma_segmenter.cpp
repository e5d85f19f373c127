#include "labanseg/authoring/segmentation/lma_segmenter.h"

#include <algorithm>
#include <cmath>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/track_gaps.h"
#include "labanseg/runtime/feature_bank.h"

namespace labanseg {

namespace {

std::vector<CandidateSpan> dense_candidates(const SegmentBand& band) {
  std::vector<CandidateSpan> out;
  out.reserve(static_cast<std::size_t>(band.candidate_count()));
  for (int a = 0; a < band.frames(); ++a) {
    for (int length = band.min_length(); length <= band.max_length(); ++length) {
      const int b = a + length - 1;
      if (b >= band.frames()) break;
      out.push_back(CandidateSpan{a, b});
    }
  }
  return out;
}

std::vector<CandidateSpan> pruned_candidates(const SegmentBand& band, const std::vector<int>& bounds) {
  std::vector<CandidateSpan> out;
  for (std::size_t p = 0; p < bounds.size(); ++p) {
    for (std::size_t q = p + 1; q < bounds.size(); ++q) {
      if (band.contains(bounds[p], bounds[q])) out.push_back(CandidateSpan{bounds[p], bounds[q]});
      if (bounds[q] - bounds[p] + 1 > band.max_length()) break;
    }
  }
  return out;
}

// The windows [m - W, m - 1] and [m + 1, m + W] around each boundary frame m (clipped to the
// take's n frames; too short ones left out), with (boundary, after?) of each.
void boundary_windows(const EffortModel& model, int n, const std::vector<int>& candidate_frames, int w,
                      std::vector<CandidateSpan>& windows, std::vector<std::pair<std::size_t, bool>>& slot) {
  windows.clear();
  slot.clear();
  // Every shifted range of a window must keep >= 2 frames (ranges_fit of the ensemble).
  const int shortest = std::max(2 * model.max_shift() + 2, (w + 1) / 2);
  for (std::size_t k = 0; k < candidate_frames.size(); ++k) {
    const int f = candidate_frames[k];
    const int b0 = std::max(0, f - w), b1 = f - 1;
    if (b1 - b0 + 1 >= shortest) windows.push_back({b0, b1}), slot.push_back({k, false});
    const int a0 = f + 1, a1 = std::min(n - 1, f + w);
    if (a1 - a0 + 1 >= shortest) windows.push_back({a0, a1}), slot.push_back({k, true});
  }
}

// The ensemble's mean Effort of the windows before and after every boundary frame, standardised
// over those windows (the take's test-time statistics of short windows).
void boundary_effort(const EffortModel& model, const FeatureBank& bank, int n, const LmaOptions& options,
                     LmaLimbAnalysis& a) {
  const std::size_t m = a.candidate_frames.size();
  a.boundary_before.assign(m * kEffortOutputCount, std::nanf(""));
  a.boundary_after.assign(m * kEffortOutputCount, std::nanf(""));
  std::vector<CandidateSpan> windows;
  std::vector<std::pair<std::size_t, bool>> slot;  // (boundary, after?)
  boundary_windows(model, n, a.candidate_frames, options.effort_window_frames, windows, slot);
  if (windows.size() < 2) return;
  EnsembleOptions eo;
  eo.standardization = options.standardization;
  eo.threads = options.threads;
  eo.cache = options.feature_cache;
  eo.cancel = options.cancel;
  EnsembleResult r;
  const Status s = evaluate_shift_ensemble(model, bank, Span<const CandidateSpan>(windows.data(), windows.size()),
                                           eo, r);
  if (s == Status::kCancelled) throw LmaCancelled();
  if (s != Status::kOk) throw InputError(std::string("shift ensemble (boundary windows): ") + status_message(s));
  for (std::size_t q = 0; q < windows.size(); ++q) {
    std::vector<float>& dst = slot[q].second ? a.boundary_after : a.boundary_before;
    std::copy(&r.mean_outputs[q * kEffortOutputCount], &r.mean_outputs[(q + 1) * kEffortOutputCount],
              &dst[slot[q].first * kEffortOutputCount]);
  }
}

// The limb's candidate segments (and, pruned, the boundary frames they join), long gaps left out.
void limb_candidates(const std::vector<LimbFrame>& frames, const LmaOptions& options, const SegmentBand& band,
                     std::vector<int>& candidate_frames, std::vector<CandidateSpan>& candidates) {
  if (options.search == SearchMode::kDense) {
    candidates = dense_candidates(band);
  } else {
    candidate_frames = pruned_boundaries(frames, options);
    candidates = pruned_candidates(band, candidate_frames);
  }
  if (!options.gaps.empty()) {
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                    [&](const CandidateSpan& c) { return overlaps_gap(c.first, c.last, options.gaps); }),
                     candidates.end());
  }
}

void check_limb_input(const EffortModel& model, int n) {
  if (n < kMinSegmentFrames) {
    throw InputError("the take has " + std::to_string(n) + " frames at 30 Hz; segmentation needs at least " +
                     std::to_string(kMinSegmentFrames) + " (0.67 s)");
  }
  std::string message;
  if (model.check_feature_bank(&message) != Status::kOk) throw InputError(message);
}

// options.feature_bank when given, else `local` prepared for the track.
const FeatureBank& limb_bank(const EffortModel& model, const std::vector<LimbFrame>& frames, const LmaOptions& options,
                             FeatureBank& local) {
  if (options.feature_bank != nullptr) return *options.feature_bank;
  prepare_limb_bank(model, frames, local);
  return local;
}

}  // namespace

void prepare_limb_bank(const EffortModel& model, const std::vector<LimbFrame>& frames, FeatureBank& bank) {
  if (bank.prepare(Span<const LimbFrame>(frames.data(), frames.size()), model.max_shift()) != Status::kOk) {
    throw InputError("feature bank: cannot prepare the limb track");
  }
}

double limb_speed_scale(const std::vector<double>& speed) {
  if (speed.empty()) return 0.0;
  std::vector<double> sorted = speed;
  const std::size_t k = (sorted.size() - 1) * 95 / 100;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  return sorted[k];
}

double pruned_threshold(const std::vector<double>& speed, const LmaOptions& options) {
  return options.pruned_speed_fraction > 0.0 ? options.pruned_speed_fraction * limb_speed_scale(speed)
                                             : options.pruned_speed_threshold;
}

std::vector<int> pruned_boundaries(const std::vector<LimbFrame>& frames, const LmaOptions& options) {
  const std::vector<double> speed = distal_speed(frames, 30.0, options.speed_sigma_s);
  const int n = static_cast<int>(frames.size());
  const double threshold = pruned_threshold(speed, options);
  std::vector<int> out = {0};
  for (int m : local_minima(speed)) {
    if (speed[static_cast<std::size_t>(m)] < threshold) out.push_back(m);
  }
  out.push_back(n - 1);
  // A long gap ends the motion before it and starts the one after it.
  for (const CandidateSpan& g : options.gaps) {
    if (g.first - 1 >= 0) out.push_back(g.first - 1);
    if (g.last + 1 < n) out.push_back(g.last + 1);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (!options.gaps.empty()) {  // a boundary inside a gap bounds no usable candidate
    out.erase(std::remove_if(out.begin(), out.end(), [&](int f) { return overlaps_gap(f, f, options.gaps); }),
              out.end());
  }
  return out;
}

double deviation_confidence(const std::vector<float>& sorted, float d) {
  if (sorted.empty() || !std::isfinite(d)) return 0.0;
  const auto above = sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), d);
  return static_cast<double>(above) / static_cast<double>(sorted.size());
}

LmaLimbAnalysis analyse_limb_lma(const EffortModel& model, const std::vector<LimbFrame>& frames,
                                 Limb limb, const LmaOptions& options) {
  const int n = static_cast<int>(frames.size());
  check_limb_input(model, n);

  LmaLimbAnalysis a;
  a.limb = limb;
  a.band = SegmentBand(n, kMinSegmentFrames, std::max(kMinSegmentFrames, options.max_segment_frames));
  FeatureBank local;
  const FeatureBank& bank = limb_bank(model, frames, options, local);
  limb_candidates(frames, options, a.band, a.candidate_frames, a.candidates);
  if (a.candidates.empty()) return a;  // no candidate pair fits the length range

  EnsembleOptions ensemble;
  ensemble.standardization = options.standardization;
  ensemble.threads = options.threads;
  ensemble.cache = options.feature_cache;
  ensemble.cancel = options.cancel;
  const Status s = evaluate_shift_ensemble(
      model, bank, Span<const CandidateSpan>(a.candidates.data(), a.candidates.size()), ensemble, a.ensemble);
  if (s == Status::kCancelled) throw LmaCancelled();
  if (s != Status::kOk) throw InputError(std::string("shift ensemble: ") + status_message(s));
  if (options.search == SearchMode::kPruned && options.effort_window_frames > 0) {
    boundary_effort(model, bank, n, options, a);
  }
  for (std::size_t c = 0; c < a.candidates.size(); ++c) {
    a.band.set(a.candidates[c].first, a.candidates[c].last, a.ensemble.deviation[c]);
  }

  const std::size_t frames_n = static_cast<std::size_t>(n);
  a.start_score.resize(frames_n);
  a.end_score.resize(frames_n);
  a.start_smooth.resize(frames_n);
  a.end_smooth.resize(frames_n);
  start_end_scores(a.band, Span<float>(a.start_score), Span<float>(a.end_score));
  // Pruned scores are sparse: smoothing across candidates that lie far apart would blur
  // unrelated boundaries, so the Gaussian runs over frames and skips the NaN between them.
  gaussian_smooth(Span<const float>(a.start_score), options.boundaries.sigma_frames, Span<float>(a.start_smooth));
  gaussian_smooth(Span<const float>(a.end_score), options.boundaries.sigma_frames, Span<float>(a.end_smooth));
  a.start_minima = significant_minima(Span<const float>(a.start_smooth), options.boundaries.rise_threshold);
  a.end_minima = significant_minima(Span<const float>(a.end_smooth), options.boundaries.rise_threshold);
  const std::vector<FrameSpan> spans = pair_boundaries(a.band, a.start_minima, a.end_minima);

  std::vector<float> sorted = a.ensemble.deviation;
  std::sort(sorted.begin(), sorted.end());
  // Candidate index of each (first, last) for looking up the Effort outputs of a segment.
  for (const FrameSpan& span : spans) {
    Segment seg;
    seg.start_frame30 = span.first;
    seg.end_frame30 = span.last;
    seg.limb = limb_name(limb);
    seg.confidence = deviation_confidence(sorted, span.score);
    const auto it = std::find_if(a.candidates.begin(), a.candidates.end(), [&](const CandidateSpan& c) {
      return c.first == span.first && c.last == span.last;
    });
    if (it != a.candidates.end()) {
      const std::size_t c = static_cast<std::size_t>(it - a.candidates.begin());
      seg.has_effort = true;
      std::copy(&a.ensemble.mean_outputs[c * kEffortOutputCount],
                &a.ensemble.mean_outputs[(c + 1) * kEffortOutputCount], seg.effort.begin());
    }
    a.segments.push_back(seg);
  }
  return a;
}

std::size_t warm_limb_lma(const EffortModel& model, const std::vector<LimbFrame>& frames, const LmaOptions& options,
                          const std::atomic<bool>* cancel) {
  if (options.feature_cache == nullptr || options.search != SearchMode::kPruned) return 0;
  const int n = static_cast<int>(frames.size());
  check_limb_input(model, n);
  const SegmentBand band(n, kMinSegmentFrames, std::max(kMinSegmentFrames, options.max_segment_frames));
  FeatureBank local;
  const FeatureBank& bank = limb_bank(model, frames, options, local);
  std::vector<int> candidate_frames;
  std::vector<CandidateSpan> spans;
  limb_candidates(frames, options, band, candidate_frames, spans);
  if (options.effort_window_frames > 0) {
    std::vector<CandidateSpan> windows;
    std::vector<std::pair<std::size_t, bool>> slot;
    boundary_windows(model, n, candidate_frames, options.effort_window_frames, windows, slot);
    if (windows.size() >= 2) spans.insert(spans.end(), windows.begin(), windows.end());
  }
  std::size_t computed = 0;
  const Status s = fill_range_cache(model, bank, Span<const CandidateSpan>(spans.data(), spans.size()),
                                    options.threads, *options.feature_cache, cancel, &computed);
  if (s != Status::kOk) throw InputError(std::string("shift ensemble (warming the range cache): ") + status_message(s));
  return computed;
}

}  // namespace labanseg
