// The stream's decisions (stream_segmenter.h, "Decisions"): the scored candidates into the
// per-limb decoders and the body decoder (interval_decoder.h, the offline `lma` decoder),
// frame by frame; what they commit becomes `ended` events; the activity gate's crossings
// become `started` events as the decoders close their frames, and `cancelled` ones.
//
// [SECTION] Candidates into decoders
// [SECTION] Motions: started, ended, cancelled
// [SECTION] decode
#include <algorithm>

#include "labanseg/runtime/segment_band.h"
#include "stream_state.h"

namespace labanseg::stream_detail {
namespace {

// A decoder's tag is the candidate's position in ctx.scored (its low 32 bits).
std::uint32_t tag_of(long long position) { return static_cast<std::uint32_t>(position & 0xffffffffLL); }
long long position_of(const StreamContextState& ctx, std::uint32_t tag) {
  const long long last = ctx.scored.end() - 1;
  return last - static_cast<long long>((static_cast<std::uint64_t>(last) - tag) & 0xffffffffULL);
}

// [SECTION] Candidates into decoders

// Frames whose candidates are all scored: [0, limb_frontier()].
long long limb_frontier(const StreamDefinition& def, const StreamLimbState& limb) {
  long long f = decided_frontier(def, limb);
  if (limb.next_to_evaluate < limb.boundaries.end()) {
    f = std::min<long long>(f, limb.boundaries[limb.next_to_evaluate].frame - 1);
  }
  return f;
}

// Adds to `decoder` the limb's scored candidates ending at `frame` (from `cursor` on, ascending
// starts) that the decoder may choose: eligible, with a positive score.
template <typename Add>
void take_candidates(const StreamContextState& ctx, const StreamLimbState& limb, long long& cursor, int frame,
                     Add&& add) {
  cursor = std::max(cursor, limb.candidates.first());
  for (; cursor < limb.candidates.end(); ++cursor) {
    const long long position = limb.candidates[cursor];
    if (!ctx.scored.holds(position)) continue;
    const ScoredCandidate& c = ctx.scored[position];
    if (c.end > frame) break;
    if (c.end == frame && c.eligible && c.score > 0.0) add(position, c);
  }
}

// [SECTION] Motions: started, ended, cancelled

SegmentEvent motion_event(const StreamContextState& ctx, SegmentEventKind kind, SegmentStream stream, int limb_index,
                          std::uint32_t motion) {
  SegmentEvent e;
  e.kind = kind;
  e.stream = stream;
  e.limb = ctx.definition->limbs[limb_index];
  e.motion = motion;
  return e;
}

// The last boundary of the limb at or before `frame` (0 when none is held).
int boundary_before(const StreamLimbState& limb, int frame) {
  for (long long p = limb.boundaries.end() - 1; p >= limb.boundaries.first(); --p) {
    if (limb.boundaries[p].frame <= frame) return limb.boundaries[p].frame;
  }
  return 0;
}

void open_motion(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream, int limb_index, int active) {
  motion.open = true;
  motion.id = ctx.next_motion_id++;
  motion.limb_index = limb_index;
  motion.active = active;
  motion.pending = -1;
  motion.start = boundary_before(ctx.limbs[limb_index], active);
  SegmentEvent e = motion_event(ctx, SegmentEventKind::kStarted, stream, limb_index, motion.id);
  ++ctx.stats.motions_started;
  emit_event(ctx, e, motion.start, active);
}

void announce(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream, int limb_index, int active) {
  if (motion.open) {
    if (motion.pending < 0) motion.pending = active, motion.pending_limb = limb_index;
    return;
  }
  open_motion(ctx, motion, stream, limb_index, active);
}

void cancel(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream);

// A committed segment: the open motion's `ended` when it holds the frame where the motion's
// activity began; when it lies after that frame the motion was not kept (`cancelled`: nothing
// can hold that frame any more) and the segment is a motion of its own (`started`, `ended`).
void report_ended(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream, const ScoredCandidate& c) {
  // (A cancel may open the motion that was pending: it may need cancelling too.)
  while (motion.open && motion.active < c.start) cancel(ctx, motion, stream);
  std::uint32_t id = 0;
  if (motion.open && motion.active <= c.end) {
    id = motion.id;
    motion.open = false;
  } else {
    id = ctx.next_motion_id++;
    SegmentEvent s = motion_event(ctx, SegmentEventKind::kStarted, stream, c.limb_index, id);
    ++ctx.stats.motions_started;
    emit_event(ctx, s, c.start, c.start);
  }
  SegmentEvent e = motion_event(ctx, SegmentEventKind::kEnded, stream, c.limb_index, id);
  for (int k = 0; k < kEffortOutputCount; ++k) e.effort[k] = c.mean12[k];
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const float* o = &c.mean12[3 * f];
    int best = 0;
    for (int k = 1; k < kEffortElementCount; ++k) best = o[k] > o[best] ? k : best;
    e.element[f] = static_cast<std::int8_t>(best);
  }
  e.deviation = c.deviation;
  e.score = static_cast<float>(c.score);
  e.confidence = c.confidence;
  ++ctx.stats.motions_ended;
  emit_event(ctx, e, c.start, c.end);
  // Activity that began after this segment is the next motion: announced now.
  if (!motion.open && motion.pending > c.end) {
    const int pending = motion.pending, limb = motion.pending_limb;
    open_motion(ctx, motion, stream, limb, pending);
  } else if (!motion.open) {
    motion.pending = -1;
  }
}

void cancel(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream) {
  SegmentEvent e = motion_event(ctx, SegmentEventKind::kCancelled, stream, motion.limb_index, motion.id);
  motion.open = false;
  ++ctx.stats.motions_cancelled;
  emit_event(ctx, e, motion.start, motion.active);
  if (motion.pending > motion.active) {
    const int pending = motion.pending, limb = motion.pending_limb;
    open_motion(ctx, motion, stream, limb, pending);
  } else {
    motion.pending = -1;
  }
}

// An open motion no segment can hold any more: every candidate holding its activity's frame
// ends within a longest segment after it, and would have been committed by now.
void check_cancel(StreamContextState& ctx, OpenMotion& motion, SegmentStream stream, int frontier) {
  if (!motion.open) return;
  const int horizon = frontier - ctx.definition->options.commit_delay_frames;
  if (horizon >= motion.active + kMaxSegmentFrames) cancel(ctx, motion, stream);
}

// Announces the limb's gate crossings at `frame` (from `cursor` on) on a track.
void announce_crossings(StreamContextState& ctx, int limb_index, long long& cursor, int frame, OpenMotion& motion,
                        SegmentStream stream) {
  const StreamLimbState& limb = ctx.limbs[limb_index];
  cursor = std::max(cursor, limb.crossings.first());
  for (; cursor < limb.crossings.end() && limb.crossings[cursor] <= frame; ++cursor) {
    announce(ctx, motion, stream, limb_index, limb.crossings[cursor]);
  }
}

// [SECTION] decode

// Closes `frame` in `decoder` and reports what it commits (horizon: commit_delay_frames back).
void close_frame(StreamContextState& ctx, IntervalDecoder& decoder, OpenMotion& motion, SegmentStream stream,
                 int frame, bool finishing) {
  decoder.close_until(frame);
  const int horizon = finishing ? frame : frame - ctx.definition->options.commit_delay_frames;
  const int n = decoder.commit(horizon, ctx.committed.data(), static_cast<int>(ctx.committed.size()));
  for (int k = 0; k < n; ++k) {
    const long long position = position_of(ctx, ctx.committed[static_cast<std::size_t>(k)].tag);
    if (ctx.scored.holds(position)) report_ended(ctx, motion, stream, ctx.scored[position]);
  }
  if (!finishing) check_cancel(ctx, motion, stream, frame);
}

void finish_track(StreamContextState& ctx, IntervalDecoder& decoder, OpenMotion& motion, SegmentStream stream) {
  close_frame(ctx, decoder, motion, stream, decoder.frontier(), true);
  while (motion.open) cancel(ctx, motion, stream);  // and the pending motion a cancel opens
}

void decode_limb(StreamContextState& ctx, int limb_index, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  StreamLimbState& limb = ctx.limbs[limb_index];
  const long long frontier = limb_frontier(def, limb);
  for (long long f = limb.decoded + 1; f <= frontier; ++f) {
    announce_crossings(ctx, limb_index, limb.limb_crossing, static_cast<int>(f), limb.motion, SegmentStream::kLimb);
    take_candidates(ctx, limb, limb.limb_cursor, static_cast<int>(f), [&](long long position, const ScoredCandidate& c) {
      (void)limb.decoder.add(DecodedInterval{c.start, c.end, c.score, tag_of(position)});
    });
    close_frame(ctx, limb.decoder, limb.motion, SegmentStream::kLimb, static_cast<int>(f), false);
    limb.decoded = f;
  }
  if (finishing) finish_track(ctx, limb.decoder, limb.motion, SegmentStream::kLimb);
}

void decode_body(StreamContextState& ctx, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  long long frontier = -1;
  for (int i = 0; i < def.limb_count; ++i) {
    const long long f = limb_frontier(def, ctx.limbs[i]);
    frontier = i == 0 ? f : std::min(frontier, f);
  }
  for (long long f = ctx.body_decoded + 1; f <= frontier; ++f) {
    for (int i = 0; i < def.limb_count; ++i) {
      announce_crossings(ctx, i, ctx.limbs[i].body_crossing, static_cast<int>(f), ctx.body_motion, SegmentStream::kBody);
    }
    // Every limb's candidates ending at f, in the offline order: ascending starts, ties in limb order.
    std::size_t n = 0;
    for (int i = 0; i < def.limb_count; ++i) {
      take_candidates(ctx, ctx.limbs[i], ctx.limbs[i].body_cursor, static_cast<int>(f),
                      [&](long long position, const ScoredCandidate&) {
                        if (n < ctx.gather.size()) ctx.gather[n++] = position;
                      });
    }
    // Insertion sort: stable, no allocation (a frame holds a few dozen candidates).
    for (std::size_t k = 1; k < n; ++k) {
      const long long moving = ctx.gather[k];
      std::size_t j = k;
      for (; j > 0 && ctx.scored[ctx.gather[j - 1]].start > ctx.scored[moving].start; --j) ctx.gather[j] = ctx.gather[j - 1];
      ctx.gather[j] = moving;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const ScoredCandidate& c = ctx.scored[ctx.gather[k]];
      (void)ctx.body_decoder.add(DecodedInterval{c.start, c.end, c.score, tag_of(ctx.gather[k])});
    }
    close_frame(ctx, ctx.body_decoder, ctx.body_motion, SegmentStream::kBody, static_cast<int>(f), false);
    ctx.body_decoded = f;
  }
  if (finishing) finish_track(ctx, ctx.body_decoder, ctx.body_motion, SegmentStream::kBody);
}

}  // namespace

void decode(StreamContextState& ctx, bool finishing) {
  const StreamDefinition& def = *ctx.definition;
  if (def.options.limb_streams) {
    for (int i = 0; i < def.limb_count; ++i) decode_limb(ctx, i, finishing);
  }
  if (def.options.body_stream) decode_body(ctx, finishing);
  std::uint64_t forgotten = 0;
  for (int i = 0; i < def.limb_count; ++i) forgotten += static_cast<std::uint64_t>(ctx.limbs[i].decoder.forgotten_frames());
  forgotten += static_cast<std::uint64_t>(ctx.body_decoder.forgotten_frames());
  ctx.stats.decoder_forgotten_frames = std::max(ctx.stats.decoder_forgotten_frames, forgotten);
}

void decoders_clear(StreamContextState& ctx) {
  ctx.body_decoder.reset();
  ctx.body_decoded = -1;
  ctx.body_motion = OpenMotion{};
  ctx.scored.clear();
  ctx.queue.clear();
  ctx.body_speed.clear();
  ctx.bank_limb = -1;
  ctx.job = EnsembleJob{};
}

}  // namespace labanseg::stream_detail
