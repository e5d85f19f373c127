// A segment event: one motion the stream segmenter confirmed (stream_segmenter.h). Plain data
// the caller polls, as ozz's track triggering hands out edges; engine adapters turn events into
// callbacks. Never holds NaN.
#pragma once

#include <cstdint>

#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/limb.h"

namespace labanseg {

struct SegmentEvent {
  std::uint32_t id = 0;      // 1, 2, 3 ... per context, in the order events were confirmed
  Limb limb = Limb::kRightArm;  // the limb (arm, or leg with StreamOptions::limbs = 4) it ran on
  // Boundaries, inclusive. Seconds on the caller's clock (the timestamps given to push()).
  double start_s = 0.0, end_s = 0.0;
  // The same boundaries as 30 Hz classifier frames and as native input frames, both counted from
  // the context's first accepted push: frame = round((time - first time) * rate).
  long long start_frame30 = 0, end_frame30 = 0;
  long long start_native_frame = 0, end_native_frame = 0;
  // The 12 Effort outputs (mean of the shift ensemble, each in [0, 1]), factor-major:
  // effort[3 * factor + element], factors Space, Time, Weight, Flow (EffortFactor), elements
  // 0 indulging, 1 neutral, 2 condensing (effort_element_name()).
  float effort[kEffortOutputCount] = {};
  // The winning element (0, 1, 2) per factor: the largest of its three outputs.
  std::int8_t element[kEffortFactorCount] = {};
  // Share of the recently evaluated candidate segments whose deviation is higher than this
  // one's, in [0, 1] (1 = the most agreed-on); deviation = D(start, end) of the ensemble.
  float confidence = 0.f;
  float deviation = 0.f;
  // When it was confirmed: the timestamp of the push() (or the last one, for finish()) that
  // confirmed it, and that minus end_s (seconds from the motion's end to its event).
  double confirmed_s = 0.0;
  double latency_s = 0.0;

  // True when the winning element of `factor` is `element` (e.g. Time, 2 = Sudden).
  bool is(EffortFactor factor, int element_index) const {
    return element[static_cast<int>(factor)] == element_index;
  }
};

}  // namespace labanseg
