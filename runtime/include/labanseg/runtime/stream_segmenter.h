// The streaming segmenter (DESIGN.md data flow, "runtime stream"; docs/runtime.md): the offline
// `lma` method (authoring: method_lma.cpp: pruned search, shift ensemble, pair score, interval
// decoder) made causal, for live skeletons.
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
// ensemble of every candidate pair as soon as its frames are in, its pair score, and the
// decoders below.
//
// Decisions (issue 20). Each candidate [a, b] is scored as the offline `lma` method scores it
// (pair_terms.h, the same code) once its frames are in, and goes to two decoders of the offline
// method's kind (interval_decoder.h, the same code): one per limb and one over all limbs (the
// body stream, what `labanseg segment` outputs). A decoder commits the segments of its current
// best set that end commit_delay_frames before its frontier; an `ended` event reports each once,
// and later segments cannot overlap it. `started` comes when a decoder reaches the frame where a
// limb's smoothed speed first reached min_peak_speed (since the last boundary); its `ended` is
// the committed segment holding that frame; `cancelled` comes when a committed segment starts
// after that frame, or when no segment can hold it any more (a longest segment later). Every
// event depends on the frames only, not on when the work ran.
//
// Latency. A candidate ending at b is scored max(Rs + 2, s + 2 + A) 30 Hz frames after b (Rs =
// the speed smoothing radius, 5 at 0.05 s; s = the model's max shift, 5 for the shipped model;
// A = effort_after_frames, 0), and committed commit_delay_frames later: 11 frames (0.37 s) at
// the defaults, plus up to one input frame and the wait in the work queue
// (minimum_latency_frames() gives the fixed part). Differences from offline, in docs/runtime.md:
//  - the terms' mean and spread are running estimates over the candidates seen so far, not
//    the take's; the effort_change and effort_contrast terms are left out;
//  - a committed segment is never revised: offline may prefer a longer one seen later;
//  - the body scale is the median over the first scale_frames frames, not the whole take;
//  - per-group models are standardised with a running estimate over the candidates seen so far
//    (StreamStandardization::kRunning), offline over the whole take's candidates;
//  - confidence ranks a segment's score among the last confidence_window candidates', not the take's;
//  - the stream decides motions only: offline `lma` also keeps behaviours whole
//    (behaviour_unexplained), which are known only seconds after they end.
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
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/pair_terms.h"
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
  // Candidates, as the offline `lma` method's defaults have them (method_lma.cpp).
  double pruned_speed_threshold = 0.75;    // body units/s: speed minima below it are boundaries
  double speed_sigma_s = 0.05;             // smoothing of that speed, seconds (<= 0.5)
  // 0: arms and legs when the legs are mapped, else the arms; 2: the arms; 4: arms and legs
  // (the leg roles must be mapped).
  int limbs = 0;
  FacingSource facing = FacingSource::kHipsIfMapped;
  StreamStandardization standardization = StreamStandardization::kModelDefault;
  // The decoder, as `lma` has it: a candidate's pair score is the weighted sum of its terms'
  // z-scores (pair_terms.h; the stream's mean and spread are running estimates over the
  // candidates scored so far) minus select_threshold; only candidates whose limb reaches
  // min_peak_speed inside them can be chosen.
  PairWeights weights = default_pair_weights();
  // The effort_change and effort_contrast terms read the Effort of the windows [m - W, m - 1]
  // and [m + 1, m + A] around each boundary m (W = effort_window_frames, 0 = both terms off; as
  // offline). The window after a boundary delays its candidates' scores by A frames: A = W is
  // offline's window (+0.67 s at W = 20), A = 0 leaves the after-windows out (as offline at a
  // take's end); a window shorter than max(2 s + 2, W / 2) frames is left out (docs/runtime.md
  // measures the trade).
  int effort_window_frames = 20;
  int effort_after_frames = 0;
  double select_threshold = -0.25;         // score units
  double min_peak_speed = 2.0;             // body units/s
  double length_prior_s = 1.5;             // the length term's typical motion length (s, > 0)
  // Where the terms' running mean and spread start: a prior standing for term_prior.count()
  // candidates, merged with those the stream scores (empty: the stream's own from the first).
  // Offline moments of a take with a huge count make the standardisation the offline one.
  PairTermMoments term_prior;
  // Commitment: a segment on the best set is reported (`ended`) once every candidate ending up
  // to this many 30 Hz frames after it is scored, and never revised. 0 = at once; larger waits
  // for later candidates that might replace it (closer to offline, later events).
  int commit_delay_frames = 4;
  // Work budget, in shifted ranges per second of input (a candidate or an Effort window is
  // (2s + 1)^2 ranges: 121 with the shipped model, ~9 us each here): a push may compute about
  // ranges_per_second x (its timestamp - the previous one) of them (9600: ~80 ranges, ~0.75 ms,
  // a push at 120 Hz; ~320 at 30 Hz, the same share of a frame; preparing a window's features
  // counts a range per 4 frames); the rest wait in a queue for the next pushes, so that no push
  // carries a whole boundary's candidates. 0 = no budget: each push computes everything it
  // made ready. The events are the same either way; only when they come moves. Four limbs
  // average ~1,600 ranges per second of motion. A queue that falls behind so far that a
  // waiting boundary's frames would leave the ring finishes that boundary at once, whatever
  // the budget (stats().catch_ups).
  double ranges_per_second = 9600.0;
  bool limb_streams = true;                // per-limb decoders (SegmentStream::kLimb)
  bool body_stream = true;                 // the body decoder (SegmentStream::kBody)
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
  std::uint64_t candidates_queued_max = 0;  // most candidates waiting at once (ranges_per_second)
  std::uint64_t catch_ups = 0;            // boundaries finished past the budget: the queue fell behind
  std::uint64_t events_confirmed = 0;     // events queued (all kinds)
  std::uint64_t events_dropped = 0;       // queued while the event queue was full (oldest lost)
  std::uint64_t events_suppressed = 0;    // events that would have held a non-finite number
  std::uint64_t motions_started = 0;      // per stream kind summed
  std::uint64_t motions_ended = 0;
  std::uint64_t motions_cancelled = 0;
  std::uint64_t decoder_forgotten_frames = 0;  // decoder floors moved by its capacity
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
  // The fixed part of an `ended` event's latency in 30 Hz frames: max(Rs + 2, s + 2) +
  // commit_delay_frames (see the header comment).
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
