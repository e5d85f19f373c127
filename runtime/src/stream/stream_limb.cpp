// The causal pipeline of one limb (stream_segmenter.h): speed minima -> candidate boundaries ->
// shift ensemble (stream_ensemble.cpp) -> end scores, their smoothing and minima -> starts paired
// from what is known -> events.
//
// [SECTION] End-effector speed and its minima (the pruned search's candidate boundaries)
// [SECTION] Boundaries and their candidates
// [SECTION] End scores, end minima and pairing
// [SECTION] push / finish
//
// The offline reference is analyse_limb_lma() with limb_signals.h's distal_speed() and
// local_minima(), which smooth and find minima with the same smoothing.h; every step below computes the same numbers in the same
// order, one frame at a time (tests/authoring/segmentation/stream_vs_offline_test.cpp compares them).
#include <algorithm>
#include <cmath>

#include "labanseg/runtime/segment_band.h"
#include "stream_state.h"

namespace labanseg::stream_detail {
namespace {

constexpr double kFps = kClassifierFps;

// [SECTION] End-effector speed and its minima (the pruned search's candidate boundaries)

double distal_distance(const LimbFrame& a, const LimbFrame& b) {
  return static_cast<double>(length(b.distal - a.distal));
}

// Raw speed of frame i from frames a and b (offline: central differences, one-sided at ends).
void set_raw_speed(StreamLimbState& limb, long long i, long long a, long long b) {
  const double dt = static_cast<double>(b - a) / kFps;
  const double v = distal_distance(limb.samples[a].frame, limb.samples[b].frame) / dt;
  limb.samples[i].raw_speed = std::isfinite(v) ? v : 0.0;
}

// Smoothed speed of frame i over the raw speeds of frames [0, known) (smoothing.h, as
// distal_speed() offline: kernel cut at 3 sigma, renormalised where frames are missing).
void set_smooth_speed(const StreamDefinition& def, StreamLimbState& limb, long long i, long long known) {
  limb.samples[i].smooth_speed = gaussian_smooth_at<double>(
      [&limb](long long j) { return limb.samples[j].raw_speed; }, i, known,
      Span<const double>(def.speed_kernel));
}

void add_boundary(StreamLimbState& limb, int frame) {
  if (!limb.boundaries.empty() && limb.boundaries.back().frame >= frame) return;
  Boundary& b = limb.boundaries.push_back();
  b.frame = frame;
  if (limb.next_to_evaluate < limb.boundaries.first()) limb.next_to_evaluate = limb.boundaries.first();
  if (limb.next_to_smooth < limb.boundaries.first()) limb.next_to_smooth = limb.boundaries.first();
}

// local_minima() fed the smoothed speed of frame i (smoothing.h's LocalMinimaTracker). A minimum
// below the threshold becomes a boundary.
void speed_minima_step(const StreamDefinition& def, StreamLimbState& limb, long long i) {
  const long long minimum = limb.speed_minima.push(i, limb.samples[i].smooth_speed);
  if (minimum >= 0 && limb.samples[minimum].smooth_speed < def.options.pruned_speed_threshold) {
    add_boundary(limb, static_cast<int>(minimum));
  }
}

// Frames whose candidacy and candidates are all decided: [0, decided_frontier()].
long long decided_frontier(const StreamDefinition& def, const StreamLimbState& limb) {
  const long long speed =
      limb.speed_minima.has_candidate() ? limb.speed_minima.candidate() - 1 : limb.smooth_count - 1;
  const long long features = limb.frame_count - 1 - def.feature_lag;
  return std::min(speed, features);
}

// [SECTION] Boundaries and their candidates

void evaluate_ready_boundaries(StreamContextState& ctx, StreamLimbState& limb, bool all) {
  const StreamDefinition& def = *ctx.definition;
  while (limb.next_to_evaluate < limb.boundaries.end()) {
    const Boundary& b = limb.boundaries[limb.next_to_evaluate];
    if (!all && b.frame + def.feature_lag > limb.frame_count - 1) break;
    evaluate_boundary(ctx, limb, limb.next_to_evaluate);
    ++limb.next_to_evaluate;
  }
}

// [SECTION] End scores, end minima and pairing

float end_score(const Boundary& b) {
  return b.end_count > 0 ? static_cast<float>(b.end_sum / b.end_count) : std::nanf("");
}
float start_score(const Boundary& b) {
  return b.start_count > 0 ? static_cast<float>(b.start_sum / b.start_count) : std::nanf("");
}

// Smoothed end score of boundary `position`: smoothing.h's gaussian_smooth_at over the
// raw end scores of the boundaries within the radius (frames >= `frames`, which the stream does
// not have, are absent as past a take's end).
float smoothed_end(StreamContextState& ctx, const StreamLimbState& limb, long long position) {
  const StreamDefinition& def = *ctx.definition;
  const int r = def.score_radius;
  const int centre = limb.boundaries[position].frame;
  float* s = ctx.start_scores.data();  // scratch, 2 r + 1 used
  for (int k = 0; k <= 2 * r; ++k) s[k] = std::nanf("");
  for (long long p = position; p >= limb.boundaries.first(); --p) {
    const int f = limb.boundaries[p].frame;
    if (f < centre - r) break;
    s[f - centre + r] = end_score(limb.boundaries[p]);
  }
  for (long long p = position + 1; p < limb.boundaries.end(); ++p) {
    const int f = limb.boundaries[p].frame;
    if (f > centre + r) break;
    s[f - centre + r] = end_score(limb.boundaries[p]);
  }
  return gaussian_smooth_at(Span<const float>(s, static_cast<std::size_t>(2 * r + 1)),
                            static_cast<std::size_t>(r), Span<const float>(def.score_kernel));
}

const CandidateResult* find_candidate(const StreamLimbState& limb, int start, int end) {
  for (long long p = limb.candidates.end() - 1; p >= limb.candidates.first(); --p) {
    const CandidateResult& c = limb.candidates[p];
    if (c.end == end && c.start == start) return &c;
    if (c.end < end) break;
  }
  return nullptr;
}

// The start minima known now for pairing with end `e`: the significant minima of the smoothed
// start scores (row means over the candidates evaluated so far), from boundary_detector's
// gaussian_smooth_at and MinimaTracker, over frames [e - 2 max + 1, e + max] (a start in
// [e - max + 1, e - min + 1] is decided by its left neighbour and the samples up to the next
// minimum). Writes them to ctx.start_minima and returns how many.
int start_minima_for(StreamContextState& ctx, const StreamLimbState& limb, int e, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  const int max_len = kMaxSegmentFrames;
  const int r = def.score_radius;
  const int lo = e - 2 * max_len + 1, hi = e + max_len;
  const int base = lo - r;
  const int span = hi + r - base + 1;
  float* s = ctx.start_scores.data();
  for (int k = 0; k < span; ++k) s[k] = std::nanf("");
  for (long long p = limb.boundaries.first(); p < limb.boundaries.end(); ++p) {
    const int f = limb.boundaries[p].frame;
    if (f >= base && f - base < span) s[f - base] = start_score(limb.boundaries[p]);
  }
  const Span<const float> scores(s, static_cast<std::size_t>(span));
  MinimaTracker tracker(def.options.boundaries.rise_threshold);
  int minima = 0;
  const int capacity = static_cast<int>(ctx.start_minima.size());
  for (long long p = limb.boundaries.first(); p < limb.boundaries.end(); ++p) {
    const int f = limb.boundaries[p].frame;
    if (f < lo || f > hi || !std::isfinite(s[f - base])) continue;
    const float smooth = gaussian_smooth_at(scores, static_cast<std::size_t>(f - base),
                                            Span<const float>(def.score_kernel));
    const int m = tracker.push(f, smooth);
    if (m >= 0 && minima < capacity) ctx.start_minima[static_cast<std::size_t>(minima++)] = m;
  }
  if (finishing) {
    const int m = tracker.finish();
    if (m >= 0 && minima < capacity) ctx.start_minima[static_cast<std::size_t>(minima++)] = m;
  }
  return minima;
}

// Pairs the confirmed end `open.frame` with every start minimum known now whose closest
// confirmed end it is (pair_boundaries()), skipping the starts it was already paired with.
void pair_open_end(StreamContextState& ctx, StreamLimbState& limb, OpenEnd& open, bool finishing) {
  const int min_len = kMinSegmentFrames, max_len = kMaxSegmentFrames;
  const int e = open.frame;
  const int minima = start_minima_for(ctx, limb, e, finishing);
  for (int q = 0; q < minima; ++q) {
    const int a = ctx.start_minima[static_cast<std::size_t>(q)];
    if (a < e - max_len + 1 || a > e - min_len + 1) continue;
    if (std::find(open.starts, open.starts + open.paired, a) != open.starts + open.paired) continue;
    // Its closest end must be e: no confirmed end in [a + min - 1, e).
    bool closer = false;
    for (long long p = limb.end_minima.end() - 1; p >= limb.end_minima.first(); --p) {
      const int other = limb.end_minima[p];
      if (other < a + min_len - 1) break;
      if (other < e) {
        closer = true;
        break;
      }
    }
    if (closer || open.paired == kMaxStartsPerEnd) continue;
    open.starts[open.paired++] = a;
    const CandidateResult* c = find_candidate(limb, a, e);
    if (c == nullptr) {
      ++ctx.stats.candidates_skipped;
      continue;
    }
    emit_event(ctx, limb, *c);
  }
}

// The end `e` is confirmed: paired now (after what a guess on it already paired), and kept
// open for late starts.
void confirm_end(StreamContextState& ctx, StreamLimbState& limb, int e, bool finishing) {
  OpenEnd open;
  open.frame = e;
  if (limb.has_guess && limb.guess.frame == e) {
    open = limb.guess;
    limb.has_guess = false;
  }
  limb.end_minima.push_back() = e;
  pair_open_end(ctx, limb, open, finishing);
  if (ctx.definition->options.late_starts && !finishing) limb.open_ends.push_back() = open;
}

// A guessed end the tracker no longer holds undecided, without having confirmed it: refuted.
void check_guess(StreamContextState& ctx, StreamLimbState& limb) {
  if (!limb.has_guess) return;
  const int g = limb.guess.frame;
  if (limb.end_tracker.waiting_index() == g || limb.end_tracker.pending_index() == g) return;
  limb.has_guess = false;
  ++ctx.stats.refuted_guesses;
}

// late_starts: re-pairs the open ends with the start scores known now; an end closes once the
// scores of all its possible starts are complete (or at the end of the stream).
void revisit_open_ends(StreamContextState& ctx, StreamLimbState& limb, long long frontier, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  for (long long p = limb.open_ends.first(); p < limb.open_ends.end(); ++p) {
    pair_open_end(ctx, limb, limb.open_ends[p], finishing);
  }
  while (!limb.open_ends.empty() &&
         (finishing || limb.open_ends[limb.open_ends.first()].frame + def.start_fill_frames <= frontier)) {
    limb.open_ends.pop_front();
  }
}

// Feeds the smoothed end scores that `frontier` makes final to the end minima tracker.
void advance_ends(StreamContextState& ctx, StreamLimbState& limb, long long frontier, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  while (limb.next_to_smooth < limb.next_to_evaluate) {
    const Boundary& b = limb.boundaries[limb.next_to_smooth];
    if (!finishing && b.frame + def.score_radius > frontier) break;
    if (b.end_count > 0) {
      const int e = limb.end_tracker.push(b.frame, smoothed_end(ctx, limb, limb.next_to_smooth));
      if (e >= 0) confirm_end(ctx, limb, e, finishing);
      check_guess(ctx, limb);
    }
    ++limb.next_to_smooth;
  }
  if (finishing) {
    const int e = limb.end_tracker.finish();
    if (e >= 0) confirm_end(ctx, limb, e, true);
    if (limb.has_guess) {
      limb.has_guess = false;
      ++ctx.stats.refuted_guesses;
    }
    return;
  }
  // Early guess: a waiting end with no candidate boundary on the way for `patience` frames
  // after its smoothed score became final is paired now.
  const int patience = def.options.end_patience_frames;
  const int c = limb.end_tracker.waiting_index();
  if (patience < 0 || c < 0 || (limb.has_guess && limb.guess.frame == c)) return;
  if (frontier - def.score_radius - c < patience) return;
  for (long long p = limb.next_to_smooth; p < limb.next_to_evaluate; ++p) {
    const Boundary& b = limb.boundaries[p];
    if (b.frame > frontier) break;
    if (b.frame > c && b.end_count > 0) return;  // the next sample is on its way: wait for it
  }
  limb.has_guess = true;
  limb.guess = OpenEnd{};
  limb.guess.frame = c;
  ++ctx.stats.guessed_ends;
  pair_open_end(ctx, limb, limb.guess, false);
}

}  // namespace

// [SECTION] push / finish

void limb_clear(StreamLimbState& limb, const StreamDefinition& def) {
  limb.samples.clear();
  limb.frame_count = limb.raw_count = limb.smooth_count = 0;
  limb.speed_minima = LocalMinimaTracker();
  limb.boundaries.clear();
  limb.next_to_evaluate = limb.next_to_smooth = 0;
  limb.end_tracker = MinimaTracker(def.options.boundaries.rise_threshold);
  limb.end_minima.clear();
  limb.open_ends.clear();
  limb.has_guess = false;
  limb.candidates.clear();
}

void limb_push(StreamContextState& ctx, StreamLimbState& limb, const LimbFrame& frame, bool valid) {
  const StreamDefinition& def = *ctx.definition;
  const long long k = limb.frame_count;
  LimbSample& sample = limb.samples.push_back();
  // A frame that is not real holds the previous one (limb_signals.h's limb_frames()).
  sample.frame = (!valid && k > 0) ? limb.samples[k - 1].frame : frame;
  ++limb.frame_count;
  if (k == 0) add_boundary(limb, 0);  // a motion may start at the stream's first frame
  // Raw speed of frame k - 1 (central; one-sided for frame 0).
  if (k >= 1) {
    const long long i = k - 1;
    set_raw_speed(limb, i, i == 0 ? 0 : i - 1, k);
    limb.raw_count = k;
  }
  // Smoothed speed of the frame whose window is now complete, then its minimum test.
  const long long ready = limb.raw_count - 1 - def.speed_radius;
  while (limb.smooth_count <= ready) {
    set_smooth_speed(def, limb, limb.smooth_count, limb.raw_count);
    speed_minima_step(def, limb, limb.smooth_count);
    ++limb.smooth_count;
  }
  const long long evaluated = limb.next_to_evaluate;
  evaluate_ready_boundaries(ctx, limb, false);
  const long long frontier = decided_frontier(def, limb);
  advance_ends(ctx, limb, frontier, false);
  if (limb.next_to_evaluate != evaluated) revisit_open_ends(ctx, limb, frontier, false);
}

void limb_finish(StreamContextState& ctx, StreamLimbState& limb) {
  const StreamDefinition& def = *ctx.definition;
  const long long n = limb.frame_count;
  if (n >= 2) {
    set_raw_speed(limb, n - 1, n - 2, n - 1);
    limb.raw_count = n;
    while (limb.smooth_count < n) {
      set_smooth_speed(def, limb, limb.smooth_count, n);
      speed_minima_step(def, limb, limb.smooth_count);
      ++limb.smooth_count;
    }
  }
  // A candidate still waiting at the last frame is no minimum (local_minima()); the last frame
  // is a boundary (a motion may end there).
  limb.speed_minima = LocalMinimaTracker();
  if (n >= 1) add_boundary(limb, static_cast<int>(n - 1));
  evaluate_ready_boundaries(ctx, limb, true);
  advance_ends(ctx, limb, n - 1, true);
  revisit_open_ends(ctx, limb, n - 1, true);
  limb_clear(limb, def);
}

}  // namespace labanseg::stream_detail
