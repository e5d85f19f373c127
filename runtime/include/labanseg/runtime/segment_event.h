// A segment event: what the stream segmenter decided about one motion (stream_segmenter.h). Plain data
// the caller polls, as ozz's track triggering hands out edges; engine adapters turn events into
// callbacks. Never holds NaN.
#pragma once

#include <cstdint>

#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/limb.h"

namespace labanseg {

// What an event says of its motion. A motion gets a `started` (provisional, as early as the limb's
// speed shows it), then exactly one of `ended` (committed: the final span and its Effort) or
// `cancelled` (the decoder did not keep it). An `ended` the early start did not see comes right
// after its own `started`.
enum class SegmentEventKind : std::uint8_t { kStarted = 0, kEnded = 1, kCancelled = 2 };

// Which decoder: kLimb decodes each limb's candidates alone (segments of one limb never
// overlap); kBody decodes every limb's together, as the offline `lma` does (no two body
// segments overlap, whatever their limbs).
enum class SegmentStream : std::uint8_t { kLimb = 0, kBody = 1 };

struct SegmentEvent {
  std::uint32_t id = 0;      // 1, 2, 3 ... per context, in the order events were queued
  std::uint32_t motion = 0;  // 1, 2, 3 ... per context: a started and its ended/cancelled share it
  SegmentEventKind kind = SegmentEventKind::kEnded;
  SegmentStream stream = SegmentStream::kBody;
  // The limb it ran on (arm, or leg with StreamOptions::limbs = 4); for a body motion the limb
  // whose candidate the body decoder chose (started: the limb that began moving).
  Limb limb = Limb::kRightArm;
  // Boundaries, inclusive. Seconds on the caller's clock (the timestamps given to push()).
  // started: start_s the candidate boundary the motion left from, end_s the frame its speed
  // showed it; cancelled: the started's span.
  double start_s = 0.0, end_s = 0.0;
  // The same boundaries as 30 Hz classifier frames and as native input frames, both counted from
  // the context's first accepted push: frame = round((time - first time) * rate).
  long long start_frame30 = 0, end_frame30 = 0;
  long long start_native_frame = 0, end_native_frame = 0;
  // ended only (zeros otherwise). The 12 Effort outputs (mean of the shift ensemble, each in
  // [0, 1]), factor-major: effort[3 * factor + element], factors Space, Time, Weight, Flow
  // (EffortFactor), elements 0 indulging, 1 neutral, 2 condensing (effort_element_name()).
  float effort[kEffortOutputCount] = {};
  // The winning element (0, 1, 2) per factor: the largest of its three outputs.
  std::int8_t element[kEffortFactorCount] = {};
  // ended: share of the recently scored candidate segments this one outscores, in [0, 1]
  // (1 = the best-scored); score = the pair score minus the select threshold (> 0: the decoder
  // only keeps those); deviation = D(start, end) of the ensemble.
  float confidence = 0.f;
  float score = 0.f;
  float deviation = 0.f;
  // A motion-type label once a classifier is set (issue 21); -1: none.
  std::int32_t label = -1;
  // When it was queued: the timestamp of the push() (or the last one, for finish()) that
  // decided it, and that minus end_s (seconds from the motion's end to its event).
  double confirmed_s = 0.0;
  double latency_s = 0.0;

  // True when the winning element of `factor` is `element` (e.g. Time, 2 = Sudden).
  bool is(EffortFactor factor, int element_index) const {
    return element[static_cast<int>(factor)] == element_index;
  }
};

const char* segment_event_kind_name(SegmentEventKind kind);  // "started", "ended", "cancelled"

}  // namespace labanseg
