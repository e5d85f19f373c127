// The stream segmenter against the offline `lma` it makes causal (issue 20, "Must show"): a take
// streamed frame by frame at its native rate (forward kinematics, as a game hands poses over),
// its body `ended` events beside `labanseg segment`'s segments with the same parameters, and
// both against the take's truth. `labanseg stream-eval` and the tests run it.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/stream_segmenter.h"

namespace labanseg {

struct StreamRun {
  std::vector<SegmentEvent> events;  // every event, in the order polled
  StreamStats stats;
};

// Streams every native frame of `take` (roles detected, or `roles` when given) and finishes.
// Throws InputError when the stream segmenter refuses the model or the skeleton.
StreamRun stream_take(const Take& take, const EffortModel& model, const StreamOptions& options,
                      const RoleMap* roles = nullptr);

// The stream options standing for `lma` with `params` (resolved): the pruned speed threshold,
// the pair weights, select threshold, activity gate, length prior and limbs.
StreamOptions stream_options_for_lma(const MethodParams& params);

// The `lma` parameters (resolved) the stream runs with by default: `lma`'s defaults and
// `overrides`, with the pruned speed threshold and the select threshold the stream's own
// (StreamOptions) unless `overrides` sets them. Offline's defaults for these two (0.5 body
// units/s, 0) were tuned together with its whole behaviours, which the stream has not; at them
// the stream's running standardisations and early commitment reproduce offline's motion level
// worse (docs/runtime.md), so the stream keeps the values tuned for the motion level (0.75, -0.25).
MethodParams stream_lma_params(const SegmentationMethod& lma, MethodParams overrides = {});

// `params` with offline `lma`'s behaviour level off (behaviour_unexplained, behaviour_motions,
// behaviour_fraction): the motions the stream decides. A whole behaviour is known only once its
// end has passed the novelty kernel (2.5 s) and its boundary refinement (2 s), past the
// latency an `ended` event may take, so the stream has no behaviour level (docs/runtime.md).
MethodParams lma_motion_level(MethodParams params);

struct StreamTakeFigures {
  std::string take;
  int offline_segments = 0;  // `lma` offline
  int ended = 0;             // body `ended` events
  int started = 0, cancelled = 0;  // body
  int limb_ended = 0;              // per-limb `ended` events (all limbs)
  int matched = 0;           // offline segments an ended event matches within 0.5 s at both ends
  int body_overlaps = 0;     // pairs of consecutive body ended events that overlap (share > 1 frame)
  int limb_overlaps = 0;     // the same within each limb's stream
  std::vector<double> latencies_s;  // body ended events: confirmed - end
  bool has_truth = false;
  int truth_spans = 0;
  MatchCounts offline_counts, stream_counts;  // against the truth (Eq. 3); offline: its motion level
  int offline_whole_segments = 0;      // offline `lma` as shipped, behaviours kept whole
  MatchCounts offline_whole_counts;    // against the truth
  StreamStats stats;
  // Both sets of segments, 30 Hz frames [start, end] (`--list`).
  std::vector<std::pair<int, int>> offline_spans, ended_spans;
};

// `options` as given (stream_options_for_lma(params) and then the caller's changes); the
// offline side is lma_motion_level(params), and offline_whole_* are `params` as given.
StreamTakeFigures evaluate_stream_take(const EvalTake& take, const EffortModel& model, const MethodParams& params,
                                       const StreamOptions& options, double tolerance_s = 0.5);

// The median and the 95th percentile of `v` (0 for none).
double quantile_of(std::vector<double> v, double q);

}  // namespace labanseg
