// The causal pipeline of one limb (stream_segmenter.h): end-effector speed -> its minima (the
// candidate boundaries) and the activity gate (`started`) -> boundaries whose frames are in go
// to the evaluation queue (stream_ensemble.cpp scores them, stream_decoder.cpp decides).
//
// [SECTION] End-effector speed and its minima (the pruned search's candidate boundaries)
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
  limb.boundary_since_crossing = true;
  if (limb.next_to_queue < limb.boundaries.first()) limb.next_to_queue = limb.boundaries.first();
  if (limb.next_to_evaluate < limb.boundaries.first()) limb.next_to_evaluate = limb.boundaries.first();
}

// local_minima() fed the smoothed speed of frame i (smoothing.h's LocalMinimaTracker). A minimum
// below the threshold becomes a boundary; a speed reaching the gate from below starts a motion.
void speed_minima_step(const StreamDefinition& def, StreamLimbState& limb, long long i) {
  const double v = limb.samples[i].smooth_speed;
  const long long minimum = limb.speed_minima.push(i, v);
  if (minimum >= 0 && limb.samples[minimum].smooth_speed < def.options.pruned_speed_threshold) {
    add_boundary(limb, static_cast<int>(minimum));
  }
  const bool above = v >= def.options.min_peak_speed;
  // A motion begins where the speed reaches the gate for the first time since the limb last
  // came to a candidate boundary (later crossings before the next boundary are the same motion).
  if (above && !limb.above_gate && limb.boundary_since_crossing) {
    limb.crossings.push_back() = static_cast<int>(i);
    limb.boundary_since_crossing = false;
  }
  limb.above_gate = above;
}

// The frame's pose, its raw speed and the smoothed speeds it completes (distal_speed() offline).
// Returns the first frame whose smoothed speed it added.
long long speed_push(const StreamDefinition& def, StreamLimbState& limb, const LimbFrame& frame, bool valid) {
  const long long k = limb.frame_count;
  LimbSample& sample = limb.samples.push_back();
  // A frame that is not real holds the previous one (limb_signals.h's limb_frames()).
  sample.frame = (!valid && k > 0) ? limb.samples[k - 1].frame : frame;
  ++limb.frame_count;
  // Raw speed of frame k - 1 (central; one-sided for frame 0).
  if (k >= 1) {
    const long long i = k - 1;
    set_raw_speed(limb, i, i == 0 ? 0 : i - 1, k);
    limb.raw_count = k;
  }
  const long long first_new = limb.smooth_count;
  const long long ready = limb.raw_count - 1 - def.speed_radius;
  while (limb.smooth_count <= ready) {
    set_smooth_speed(def, limb, limb.smooth_count, limb.raw_count);
    ++limb.smooth_count;
  }
  return first_new;
}

// The last frame's raw speed (one-sided) and the smoothed speeds left. Returns as speed_push.
long long speed_finish(const StreamDefinition& def, StreamLimbState& limb) {
  const long long n = limb.frame_count;
  const long long first_new = limb.smooth_count;
  if (n >= 2) {
    set_raw_speed(limb, n - 1, n - 2, n - 1);
    limb.raw_count = n;
    while (limb.smooth_count < n) {
      set_smooth_speed(def, limb, limb.smooth_count, n);
      ++limb.smooth_count;
    }
  }
  return first_new;
}



}  // namespace

// [SECTION] push / finish

long long decided_frontier(const StreamDefinition& def, const StreamLimbState& limb) {
  if (limb.finished) return limb.frame_count - 1;
  const long long speed =
      limb.speed_minima.has_candidate() ? limb.speed_minima.candidate() - 1 : limb.smooth_count - 1;
  const long long features = limb.frame_count - 1 - def.ready_lag;
  return std::min(speed, features);
}

void queue_ready_boundaries(StreamContextState& ctx, int limb_index, bool all) {
  const StreamDefinition& def = *ctx.definition;
  StreamLimbState& limb = ctx.limbs[limb_index];
  while (limb.next_to_queue < limb.boundaries.end()) {
    const Boundary& b = limb.boundaries[limb.next_to_queue];
    if (!all && b.frame + def.ready_lag > limb.frame_count - 1) break;
    ctx.queue.push_back() = QueuedBoundary{limb_index, limb.next_to_queue};
    ++limb.next_to_queue;
  }
}

void limb_clear(StreamLimbState& limb, const StreamDefinition& def) {
  (void)def;
  limb.samples.clear();
  limb.frame_count = limb.raw_count = limb.smooth_count = 0;
  limb.speed_minima = LocalMinimaTracker();
  limb.boundaries.clear();
  limb.next_to_queue = limb.next_to_evaluate = 0;
  limb.candidates.clear();
  limb.limb_cursor = limb.body_cursor = 0;
  limb.decoder.reset();
  limb.decoded = -1;
  limb.finished = false;
  limb.above_gate = false;
  limb.boundary_since_crossing = true;
  limb.crossings.clear();
  limb.limb_crossing = limb.body_crossing = 0;
  limb.motion = OpenMotion{};
}

void limb_push(StreamContextState& ctx, StreamLimbState& limb, const LimbFrame& frame, bool valid) {
  const StreamDefinition& def = *ctx.definition;
  if (limb.frame_count == 0) add_boundary(limb, 0);  // a motion may start at the stream's first frame
  const long long first_new = speed_push(def, limb, frame, valid);
  for (long long i = first_new; i < limb.smooth_count; ++i) speed_minima_step(def, limb, i);
  queue_ready_boundaries(ctx, static_cast<int>(&limb - ctx.limbs), false);
}

void pelvis_push(StreamContextState& ctx, const LimbFrame& frame, bool valid) {
  (void)speed_push(*ctx.definition, ctx.pelvis, frame, valid);
}

void limb_finish(StreamContextState& ctx, StreamLimbState& limb) {
  const StreamDefinition& def = *ctx.definition;
  const long long first_new = speed_finish(def, limb);
  for (long long i = first_new; i < limb.smooth_count; ++i) speed_minima_step(def, limb, i);
  // A candidate still waiting at the last frame is no minimum (local_minima()); the last frame
  // is a boundary (a motion may end there).
  limb.speed_minima = LocalMinimaTracker();
  const long long n = limb.frame_count;
  if (n >= 1) add_boundary(limb, static_cast<int>(n - 1));
  limb.finished = true;
  queue_ready_boundaries(ctx, static_cast<int>(&limb - ctx.limbs), true);
}

void pelvis_finish(StreamContextState& ctx) { (void)speed_finish(*ctx.definition, ctx.pelvis); }

}  // namespace labanseg::stream_detail
