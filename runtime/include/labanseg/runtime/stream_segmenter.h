// The streaming segmenter (DESIGN.md data flow, "runtime stream"; docs/runtime.md): the offline
// LMA segmentation of one limb (authoring/lma_segmenter.h, analyse_limb_lma, pruned search) made
// causal, for live skeletons.
//
// Job style (ozz-animation): a StreamSegmenter is built once from an EffortModel and a skeleton
// description and is immutable afterwards; each character has a StreamContext the caller owns,
// holding every per-character state (ring buffers sized at creation). push() feeds one input
// frame, poll() hands out the SegmentEvents confirmed since the last poll.
//
//   StreamSegmenter seg;  StreamSegmenter::create(model, skeleton, {}, seg);
//   StreamContext ctx;    seg.make_context(ctx);
//   every frame:  seg.push(ctx, joint_xyz, t);  n = seg.poll(ctx, events);
//
// What push() does, per frame: the role joints' mean positions -> the runtime's PoseResampler
// (any input rate -> the classifier's 30 Hz) -> body frame (facing from the hips or shoulders,
// scale fixed from the first `scale_frames` 30 Hz frames) -> per limb: the end effector's
// smoothed speed and its minima below the threshold (the candidate boundaries), the shift
// ensemble's deviation D(a, b) of every candidate pair as soon as its frames are in, the end
// score of each boundary (mean D of the candidates ending there), its Gaussian smoothing and
// minima (boundary_detector.h, the same code the offline decoder runs), and for each confirmed
// end the starts paired from what is known then.
//
// Causality and latency. The offline decoder keeps an end boundary e when the smoothed end
// score of the next boundary e2 > e is higher; that score is final once e2 + R frames have their
// candidates decided, R = ceil(3 sigma) (6 frames at the default sigma 2), and a frame's
// candidacy and candidates are decided max(Rs + 2, s + 2) frames after it (Rs = the speed
// smoothing radius, 5 at 0.05 s; s = the model's max shift). The exact decision therefore comes
// (e2 - e) + R + max(Rs + 2, s + 2) 30 Hz frames after the motion's end, plus up to one input
// frame: 13 frames (0.43 s) plus the gap to the next boundary at the defaults
// (minimum_latency_frames() gives the fixed part). By default an end that no boundary follows is
// also paired as soon as its own score is final, 13 frames after it (a guess; see
// StreamOptions::end_patience_frames). With the same body scale and training-set
// standardisation, every event's numbers are the offline candidate's, and the exact decisions
// are the offline ones. Differences from offline, all documented in docs/runtime.md:
//  - start boundaries are the minima of the start scores known when an end is confirmed (a start
//    score is the mean over candidates whose end is already decided; offline it uses every end);
//  - the body scale is the median over the first scale_frames frames, not the whole take;
//  - per-group models are standardised with a running estimate over the candidates seen so far
//    (StreamStandardization::kRunning), offline over the whole take's candidates;
//  - confidence ranks a segment among the last confidence_window candidates, not the take's.
//
// Robustness (counted in StreamStats, never a crash or a NaN event): a frame with a NaN,
// infinite or absurd (> 1e6) coordinate in a mapped joint holds the last good pose; a repeated
// timestamp is ignored; an earlier one is ignored, unless it goes back by more than max_gap_s
// (a restarted clock), which ends the stream and starts a new one; a gap longer than max_gap_s
// also ends the stream (events are confirmed as at the end of a take) and starts a new one,
// keeping the body scale; shorter gaps (dropped frames) are interpolated by the resampler.
//
// Allocation and threads. create() and make_context() allocate; push(), poll() and finish()
// never do (tests/runtime/stream/stream_segmenter_test.cpp counts). A segmenter is const after create:
// contexts may be pushed from different threads at once, one thread per context.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "labanseg/runtime/body_frame.h"
#include "labanseg/runtime/boundary_detector.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/segment_event.h"
#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

// The skeleton whose frames are pushed.
struct StreamSkeleton {
  // Names of the joints, in the order of each pushed frame's positions. Roles are detected from
  // them (detect_roles); `roles` (when given) wins for the roles it maps.
  Span<const std::string_view> joint_names;
  const RoleMap* roles = nullptr;
  // The input's nominal rate in Hz (60, 90, 120 ...): native frame numbers of events and the
  // dropped-frame count. Timestamps, not this rate, drive the resampling.
  double native_fps = 0.0;
};

enum class StreamStandardization {
  kModelDefault,  // per-group models: kRunning; training-set models: kTraining
  kTraining,      // the model's training mean/std
  kRunning,       // mean/std over the unshifted windows of the candidates evaluated so far
};

struct StreamOptions {
  // The decoder, as LmaOptions (authoring/lma_segmenter.h) has it.
  BoundaryParams boundaries;               // sigma (30 Hz frames, <= 15), rise threshold
  double pruned_speed_threshold = 1.5;     // body units/s: speed minima below it are boundaries
  double speed_sigma_s = 0.05;             // smoothing of that speed, seconds (<= 0.5)
  int limbs = 2;                           // 2 = both arms, 4 = arms and legs (legs mapped)
  FacingSource facing = FacingSource::kHipsIfMapped;
  StreamStandardization standardization = StreamStandardization::kModelDefault;
  // Early guesses (default 0). -1: an end is only confirmed as the offline decoder decides it, when the
  // next candidate boundary's smoothed score is final. P >= 0: when no candidate boundary
  // follows within P frames after a waiting end's own smoothed score is final, that end is
  // also paired at once (a guess that the score rises next), at most R + lag + P frames after
  // it; the exact decision still runs, adds the pairs the guess missed, and a guess it refutes
  // is counted in StreamStats::refuted_guesses (its events stay: events are never retracted).
  int end_patience_frames = 0;
  // Starts: false pairs an end once, with the start minima known when it is confirmed. true
  // also re-pairs it while the start scores of its possible starts fill in (until they are
  // complete, 80 + R frames after the end), emitting late the pairs that appear: closer to the
  // offline segments, some events later.
  bool late_starts = true;
  int running_warmup_candidates = 16;      // kRunning: training stats until this many candidates
  int scale_frames = 30;                   // 30 Hz frames whose median body scale is kept (>= 1)
  double max_gap_s = 0.5;                  // a longer timestamp gap ends the stream (s, > 0, <= 10)
  int event_capacity = 64;                 // events kept between polls; the oldest are dropped
  int confidence_window = 2048;            // candidates the confidence ranks against
};

// What push() met and how it dealt with it. Counters since make_context() or reset().
struct StreamStats {
  std::uint64_t frames_pushed = 0;        // push() calls
  std::uint64_t frames_accepted = 0;      // frames that reached the resampler
  std::uint64_t frames30 = 0;             // 30 Hz frames produced
  std::uint64_t wrong_size_frames = 0;    // joint_xyz of the wrong size (kInvalidArgument)
  std::uint64_t nonfinite_timestamps = 0; // NaN or infinite timestamps (kInvalidArgument)
  std::uint64_t invalid_frames = 0;       // a mapped joint NaN/inf/absurd: last good pose held
  std::uint64_t frames_before_first_valid = 0;  // invalid frames before any good one: skipped
  std::uint64_t repeated_timestamps = 0;  // equal to the previous one: ignored
  std::uint64_t out_of_order_timestamps = 0;  // earlier than the previous one: ignored
  std::uint64_t dropped_frames = 0;       // frames missing in short gaps (estimated from native_fps)
  std::uint64_t stream_restarts = 0;      // gaps > max_gap_s or clock restarts: stream ended, restarted
  std::uint64_t candidates_evaluated = 0; // candidate segments through the shift ensemble
  std::uint64_t candidates_skipped = 0;   // candidates whose frames had left the ring buffer
  std::uint64_t events_confirmed = 0;
  std::uint64_t events_dropped = 0;       // confirmed while the event queue was full (oldest lost)
  std::uint64_t events_suppressed = 0;    // events that would have held a non-finite number
  std::uint64_t guessed_ends = 0;         // ends paired early (end_patience_frames >= 0)
  std::uint64_t refuted_guesses = 0;      // of those, ends the exact decoder did not keep
};

class StreamSegmenter;

// Per-character state: everything push() changes. Created by StreamSegmenter::make_context();
// move-only; must not outlive its segmenter (nor the segmenter's model).
class StreamContext {
 public:
  StreamContext();
  ~StreamContext();
  StreamContext(StreamContext&&) noexcept;
  StreamContext& operator=(StreamContext&&) noexcept;
  StreamContext(const StreamContext&) = delete;
  StreamContext& operator=(const StreamContext&) = delete;

  bool empty() const { return state_ == nullptr; }
  const StreamStats& stats() const;  // zeros for an empty context
  // Bytes this context allocated at creation (ring buffers, the feature bank's window).
  std::size_t memory_bytes() const;

 private:
  friend class StreamSegmenter;
  std::unique_ptr<struct StreamContextState> state_;
};

class StreamSegmenter {
 public:
  StreamSegmenter();
  ~StreamSegmenter();
  StreamSegmenter(StreamSegmenter&&) noexcept;
  StreamSegmenter& operator=(StreamSegmenter&&) noexcept;
  StreamSegmenter(const StreamSegmenter&) = delete;
  StreamSegmenter& operator=(const StreamSegmenter&) = delete;

  // Builds the immutable definition. Keeps a pointer to `model` (which must outlive the
  // segmenter and its contexts). Returns kInvalidArgument for an empty model, no joints, a bad
  // rate or options out of range; kMissingRole when a required role (or a leg role with
  // limbs = 4) is not mapped; kVersionMismatch when the model was built for another feature
  // bank. `message` (when given) says what, in one line. Allocates.
  static Status create(const EffortModel& model, const StreamSkeleton& skeleton,
                       const StreamOptions& options, StreamSegmenter& out,
                       std::string* message = nullptr);

  bool empty() const { return definition_ == nullptr; }
  int joint_count() const;
  const StreamOptions& options() const;
  const RoleMap& roles() const;
  // Limbs segmented (StreamOptions::limbs) and the i-th of them.
  int limb_count() const;
  Limb limb(int i) const;
  // The fixed part of the confirmation latency in 30 Hz frames: R + max(Rs + 2, s + 2) (see the
  // header comment); an event comes this many frames after the next boundary past its end.
  int minimum_latency_frames() const;

  // Allocates a context's state (ring buffers sized from the model's max shift, the 100-frame
  // maximum segment and the smoothing radii). kInvalidArgument for an empty segmenter.
  Status make_context(StreamContext& out) const;

  // Feeds one frame: `joint_xyz` holds joint_count() x 3 world positions (x, y, z per joint, Y
  // up, any length unit), `timestamp_s` the frame's time in seconds (increasing). Returns
  // kInvalidArgument (and counts it) for a context of another segmenter, a wrong-sized span or
  // a non-finite timestamp; every other oddity is handled as the header comment says and returns
  // kOk. No allocation.
  Status push(StreamContext& context, Span<const float> joint_xyz, double timestamp_s) const;

  // Moves up to out.size() confirmed events, oldest first, into `out`; returns how many. Events
  // that do not fit stay queued. No allocation.
  int poll(StreamContext& context, Span<SegmentEvent> out) const;

  // The stream ended (the character left, the take is over): confirms what the end of the data
  // allows, as the offline segmenter does at a take's last frame. The context then starts a new
  // stream on the next push (keeping its body scale). No allocation.
  Status finish(StreamContext& context) const;

  // Forgets the context's stream, body scale, queued events and stats.
  void reset(StreamContext& context) const;

 private:
  std::unique_ptr<const struct StreamDefinition> definition_;
};

}  // namespace labanseg
