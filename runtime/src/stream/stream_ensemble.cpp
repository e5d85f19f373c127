// The shift ensemble and pair score of the stream segmenter: for each candidate [a, b] of a
// queued boundary b, the features of the (2s+1)^2 shifted ranges, standardised, through the
// model's shift classifiers, and Eq. 1-2 — with the functions evaluate_shift_ensemble() uses
// (FeatureBank::evaluate_selected, EffortStandardizer::apply, evaluate_shift_rows,
// ensemble_deviation), so the numbers are the offline ones — then its pair terms and score
// (pair_terms.h). The queue is worked through in order, at most `budget` candidates a call.
//
// The feature bank is re-prepared on a bounded window of the limb's ring buffer, [min a - s - 2,
// b + s + 2]: two frames beyond every range so that the bank's central differences read real
// frames, as they do offline inside a take, and at the stream's start (frame 0) or end the
// bank's own held-frame padding, as offline at a take's ends. The bank keeps its storage, so a
// window no longer than the first (largest) one, prepared at context creation, allocates
// nothing.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "labanseg/runtime/segment_band.h"
#include "labanseg/runtime/shift_ensemble.h"
#include "stream_state.h"

namespace labanseg::stream_detail {

void RunningStandardizer::add(const float* unshifted, long long warmup) {
  const std::size_t u = mean.size();
  ++count;
  const double n = static_cast<double>(count);
  for (std::size_t i = 0; i < u; ++i) {
    const double x = unshifted[i];
    const double delta = x - mean[i];
    mean[i] += delta / n;
    m2[i] += delta * (x - mean[i]);
  }
  if (count < warmup) return;
  for (std::size_t i = 0; i < u; ++i) {
    const double sd = std::sqrt(std::max(0.0, m2[i] / n));
    standardizer.mean[i] = static_cast<float>(mean[i]);
    standardizer.scale[i] = sd > EffortStandardizer::kMinStd ? static_cast<float>(1.0 / sd) : 0.f;
  }
}

namespace {

// The ensemble of one range [a, b] (a candidate or an Effort window), resumable: the features
// of its (2s+1)^2 shifted ranges, up to `budget` of them a call (shift index order), on the
// prepared bank whose frame 0 is stream frame `w0`; true once every range is in ctx.rows.
bool job_ranges(StreamContextState& ctx, int w0, int a, int b, long long& budget) {
  const StreamDefinition& def = *ctx.definition;
  EnsembleJob& job = ctx.job;
  if (!job.active || job.a != a || job.b != b) job = EnsembleJob{true, a, b, 0, false};
  const int s = def.max_shift, side = 2 * s + 1;
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  const Span<const int> features(def.features.data(), def.features.size());
  while (job.next < def.shift_count && budget != 0) {
    const int k = job.next++;
    if (budget > 0) --budget;
    const int i = k / side - s, j = k % side - s;  // effort_shift_index's inverse
    float* row = ctx.rows.data() + static_cast<std::size_t>(k) * u;
    if (def.evaluate_all_features) {
      if (ctx.bank.evaluate(a + i - w0, b + j - w0, Span<float>(ctx.all_features)) != Status::kOk) {
        job.failed = true;
        continue;
      }
      for (std::size_t q = 0; q < u; ++q) row[q] = ctx.all_features[static_cast<std::size_t>(def.features[q])];
    } else if (ctx.bank.evaluate_selected(a + i - w0, b + j - w0, features, Span<float>(row, u)) != Status::kOk) {
      job.failed = true;
    }
  }
  return job.next == def.shift_count;
}

// The job's ranges are in: standardised, through the model's shift classifiers, Eq. 1-2 — with
// the functions evaluate_shift_ensemble() uses, so the numbers are the offline ones. The
// deviation, mean outputs and label agreement into `out`; false when a range or net failed
// (never expected: the window covers every range).
bool job_finish(StreamContextState& ctx, RunningStandardizer& inputs, ScoredCandidate& out, float& agreement) {
  const StreamDefinition& def = *ctx.definition;
  EnsembleJob& job = ctx.job;
  job.active = false;
  if (job.failed) return false;
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  if (def.running_standardizer) {
    inputs.add(ctx.rows.data() + static_cast<std::size_t>(def.model->unshifted_index()) * u,
               def.options.running_warmup_candidates);
  }
  inputs.standardizer.apply(Span<float>(ctx.rows), def.shift_count);
  const Span<const float> rows(ctx.rows);
  for (int k = 0; k < def.shift_count; ++k) {
    const Status st = evaluate_shift_rows(
        *def.model, k, rows, &def.row_index[static_cast<std::size_t>(k)], 1, 1,
        Span<float>(ctx.outputs.data() + static_cast<std::size_t>(k) * kEffortOutputCount, kEffortOutputCount),
        Span<float>(ctx.net_scratch));
    if (st != Status::kOk) return false;
  }
  out.start = job.a;
  out.end = job.b;
  out.deviation = ensemble_deviation(Span<const float>(ctx.outputs), def.shift_count,
                                     Span<float>(out.mean12, kEffortOutputCount));
  agreement = ensemble_label_agreement(Span<const float>(ctx.outputs), def.shift_count,
                                       Span<const float>(out.mean12, kEffortOutputCount));
  return std::isfinite(out.deviation);
}

// The pair score of an evaluated candidate (pair_terms.h, as method_lma.cpp scores offline),
// standardised with the moments of every candidate scored so far, this one included.
void score_candidate(StreamContextState& ctx, const StreamLimbState& limb, long long start_position,
                     long long end_position, ScoredCandidate& c, float agreement) {
  const StreamDefinition& def = *ctx.definition;
  const auto speed = [&limb](int f) { return limb.samples[f].smooth_speed; };
  const auto body = [&ctx](int f) { return ctx.body_speed[f]; };
  double terms[kPairTermCount] = {};
  terms[static_cast<int>(PairTerm::kDepth)] = depth_term_of(speed, c.start, c.end);
  terms[static_cast<int>(PairTerm::kSingle)] = single_term_of(speed, c.start, c.end);
  terms[static_cast<int>(PairTerm::kPosture)] = posture_term_of(limb.samples[c.start].frame, limb.samples[c.end].frame);
  terms[static_cast<int>(PairTerm::kLabelAgreement)] = static_cast<double>(agreement);
  terms[static_cast<int>(PairTerm::kDeviation)] = -static_cast<double>(c.deviation);
  terms[static_cast<int>(PairTerm::kBodyDepth)] = depth_term_of(body, c.start, c.end);
  terms[static_cast<int>(PairTerm::kLength)] = length_term_of(c.start, c.end, def.options.length_prior_s);
  if (def.effort_window > 0) {  // the Effort windows' terms (pair_score.cpp's compute_pair_terms)
    const Boundary& a = limb.boundaries[start_position];
    const Boundary& b = limb.boundaries[end_position];
    double inside = 0.0;
    for (long long p = start_position + 1; p < end_position; ++p) {
      const double cm = limb.boundaries[p].change;
      if (std::isfinite(cm)) inside = std::max(inside, cm);
    }
    terms[static_cast<int>(PairTerm::kEffortChange)] = effort_change_term_of(a.change, b.change_short, inside);
    terms[static_cast<int>(PairTerm::kEffortContrast)] = effort_contrast_term_of(c.mean12, a.before, b.after_short);
  }
  ctx.moments.add(terms);
  c.score = ctx.moments.score(terms, def.weights) - def.options.select_threshold;
  c.eligible = peak_speed(speed, c.start, c.end) >= def.options.min_peak_speed;
}

// The bank holds the boundary's window (prepared again only when another window used it).
bool prepare_window(StreamContextState& ctx, int limb_index, const Boundary& end) {
  if (ctx.bank_limb == limb_index && ctx.bank_w0 == end.w0 && ctx.bank_frames == end.frames) return true;
  const StreamDefinition& def = *ctx.definition;
  const StreamLimbState& limb = ctx.limbs[limb_index];
  for (int f = 0; f < end.frames; ++f) ctx.window[static_cast<std::size_t>(f)] = limb.samples[end.w0 + f].frame;
  ctx.bank_limb = -1;
  if (ctx.bank.prepare(Span<const LimbFrame>(ctx.window.data(), static_cast<std::size_t>(end.frames)), def.max_shift) !=
      Status::kOk) {
    return false;
  }
  ctx.bank_limb = limb_index;
  ctx.bank_w0 = end.w0;
  ctx.bank_frames = end.frames;
  return true;
}

// The mean Effort of the window [first, last] into `out` (NaN first output when it is shorter
// than the shortest window, or the ensemble refused it): lma_segmenter.cpp's boundary_effort().
// Resumable: false while its ranges are not all in (budget spent).
bool window_effort(StreamContextState& ctx, RunningStandardizer& inputs, const Boundary& end, int first, int last,
                   float* out, long long& budget) {
  out[0] = std::nanf("");
  if (last - first + 1 < ctx.definition->effort_shortest) return true;
  if (!job_ranges(ctx, end.w0, first, last, budget)) return false;
  ScoredCandidate w;
  float agreement = 0.f;
  if (job_finish(ctx, inputs, w, agreement)) std::copy(w.mean12, w.mean12 + kEffortOutputCount, out);
  return true;
}

// First visit of a queued boundary b: its starts (earlier boundaries a with 20 <= b - a + 1 <=
// 100, pruned_candidates()) and the feature window (two frames beyond every shifted range of the
// candidates and of b's Effort windows, clamped to the stream), prepared in the bank.
void begin_boundary(StreamContextState& ctx, int limb_index, long long position, long long& budget) {
  const StreamDefinition& def = *ctx.definition;
  StreamLimbState& limb = ctx.limbs[limb_index];
  Boundary& end = limb.boundaries[position];
  const int b = end.frame;
  long long first_start = position;
  while (first_start - 1 >= limb.boundaries.first() &&
         b - limb.boundaries[first_start - 1].frame + 1 <= kMaxSegmentFrames) {
    --first_start;
  }
  long long last_start = first_start - 1;  // inclusive; none yet
  for (long long p = first_start; p < position; ++p) {
    if (b - limb.boundaries[p].frame + 1 >= kMinSegmentFrames) last_start = p;
  }
  const int lag = def.feature_lag;
  const long long last_frame = limb.frame_count - 1;
  const int before0 = std::max(0, b - def.effort_window);
  const int after1 = static_cast<int>(std::min<long long>(last_frame, static_cast<long long>(b) + def.effort_after));
  const long long held_first = limb.samples.first();
  auto window_start = [&](long long p) {
    const int lo = p <= last_start ? std::min(limb.boundaries[p].frame, before0) : before0;
    return std::max<long long>(0, lo - lag);
  };
  while (first_start <= last_start && window_start(first_start) < held_first) {
    ++ctx.stats.candidates_skipped;  // its frames left the ring (a stalled speed plateau)
    ++first_start;
  }
  end.next_start = first_start;
  end.last_start = last_start;
  end.before[0] = end.after[0] = end.after_short[0] = std::nanf("");
  end.change = end.change_short = std::nan("");
  end.after_done = def.effort_window == 0;
  end.next_after = first_start;
  end.after_last = after1;
  end.w0 = static_cast<int>(std::max(window_start(first_start), held_first));
  end.frames = static_cast<int>(std::min<long long>(last_frame, static_cast<long long>(std::max(b, after1)) + lag)) - end.w0 + 1;
  end.usable = end.frames <= static_cast<int>(ctx.window.size()) && prepare_window(ctx, limb_index, end);
  // Preparing the bank costs about a shifted range's features per 4 frames (measured on 86_01).
  if (budget > 0) budget = std::max<long long>(0, budget - std::max(1, end.frames / 4));
  if (!end.usable && last_start >= first_start) {
    ctx.stats.candidates_skipped += static_cast<std::uint64_t>(last_start - first_start + 1);
  }
}

// A boundary's work (stream_state.h's Boundary::stage), as far as `budget` (shifted ranges)
// goes: the window, the Effort window before, the one after, then its candidates. Returns true
// once the boundary is complete.
bool boundary_work(StreamContextState& ctx, const QueuedBoundary& q, long long& budget) {
  const StreamDefinition& def = *ctx.definition;
  StreamLimbState& limb = ctx.limbs[q.limb_index];
  Boundary& end = limb.boundaries[q.position];
  if (end.stage == 0) {
    begin_boundary(ctx, q.limb_index, q.position, budget);
    end.stage = 1;
  }
  const bool windows = end.usable && def.effort_window > 0;
  if (end.stage == 1) {
    const int before0 = std::max(0, end.frame - def.effort_window);
    if (windows && std::max(0, before0 - def.feature_lag) >= end.w0) {
      if (budget == 0 || !prepare_window(ctx, q.limb_index, end)) return false;
      if (!window_effort(ctx, ctx.window_inputs, end, before0, end.frame - 1, end.before, budget)) return false;
    }
    end.stage = 2;
  }
  if (end.stage == 2) {
    if (windows && def.effort_after > 0) {
      if (budget == 0 || !prepare_window(ctx, q.limb_index, end)) return false;
      if (!window_effort(ctx, ctx.window_inputs, end, end.frame + 1, end.after_last, end.after_short, budget)) return false;
    }
    end.change_short = effort_change_point(end.before, end.after_short);
    if (def.effort_after == def.effort_window) {  // the short window is offline's
      std::copy(end.after_short, end.after_short + kEffortOutputCount, end.after);
      end.change = end.change_short;
      end.after_done = true;
    }
    end.stage = 3;
  }
  if (end.stage == 3) {
    // The earlier boundaries' offline after-windows that this window holds (they start or
    // pass inside this boundary's candidates).
    const bool finished = limb.finished;
    for (; windows && end.next_after < q.position; ++end.next_after) {
      if (!limb.boundaries.holds(end.next_after)) continue;
      Boundary& p = limb.boundaries[end.next_after];
      if (p.after_done || !p.stage) continue;
      const int last = std::min(p.frame + def.effort_window, static_cast<int>(limb.frame_count - 1));
      if (last > end.after_last || (!finished && p.frame + def.effort_window > limb.frame_count - 1)) continue;
      if (budget == 0 || !prepare_window(ctx, q.limb_index, end)) return false;
      if (!window_effort(ctx, ctx.window_inputs, end, p.frame + 1, last, p.after, budget)) return false;
      p.change = effort_change_point(p.before, p.after);
      p.after_done = true;
    }
    end.stage = 4;
  }
  while (end.usable && end.next_start <= end.last_start) {
    if (budget == 0 || !prepare_window(ctx, q.limb_index, end)) return false;
    const long long start = end.next_start;
    if (!limb.boundaries.holds(start)) {
      ++ctx.stats.candidates_skipped;
      ++end.next_start;
      continue;
    }
    if (!job_ranges(ctx, end.w0, limb.boundaries[start].frame, end.frame, budget)) return false;
    ++end.next_start;
    ScoredCandidate c;
    c.limb_index = q.limb_index;
    float agreement = 0.f;
    if (!job_finish(ctx, ctx.candidate_inputs, c, agreement)) {
      ++ctx.stats.candidates_skipped;
      continue;
    }
    ++ctx.stats.candidates_evaluated;
    score_candidate(ctx, limb, start, q.position, c, agreement);
    record_score(ctx, c.score);
    c.confidence = score_rank(ctx, c.score);
    limb.candidates.push_back() = ctx.scored.end();
    ctx.scored.push_back() = c;
  }
  return true;
}

}  // namespace

void evaluate_queue(StreamContextState& ctx, long long& budget) {
  while (!ctx.queue.empty() && budget != 0) {
    const QueuedBoundary q = ctx.queue[ctx.queue.first()];
    StreamLimbState& limb = ctx.limbs[q.limb_index];
    if (!limb.boundaries.holds(q.position)) {  // left the ring while it waited
      ctx.queue.pop_front();
      continue;
    }
    // Catching up: a boundary whose frames are about to leave the ring is finished now, whatever
    // the budget (the queue fell behind: the input brings more candidates than the budget).
    const StreamDefinition& def = *ctx.definition;
    const long long earliest = std::max<long long>(0, static_cast<long long>(limb.boundaries[q.position].frame) -
                                                          kMaxSegmentFrames - def.effort_window - def.feature_lag);
    const long long frames_left = earliest - (limb.frame_count - static_cast<long long>(limb.samples.capacity()));
    long long unlimited = -1;
    const bool catch_up = budget >= 0 && frames_left < def.max_ticks_per_push + 2;
    if (catch_up) ++ctx.stats.catch_ups;
    if (!boundary_work(ctx, q, catch_up ? unlimited : budget)) break;  // the budget ran out inside it
    ctx.queue.pop_front();
    limb.next_to_evaluate = q.position + 1;
  }
  std::uint64_t waiting = 0;
  for (long long p = ctx.queue.first(); p < ctx.queue.end(); ++p) {
    const QueuedBoundary& q = ctx.queue[p];
    const StreamLimbState& limb = ctx.limbs[q.limb_index];
    if (!limb.boundaries.holds(q.position)) continue;
    const Boundary& b = limb.boundaries[q.position];
    waiting += b.stage == 4 ? static_cast<std::uint64_t>(std::max<long long>(0, b.last_start - b.next_start + 1)) : 1;
  }
  ctx.stats.candidates_queued_max = std::max(ctx.stats.candidates_queued_max, waiting);
}

// Confidence: the share of the recent candidates' scores below this one (stored negated and
// kept sorted ascending: the share above a stored value is the share scored lower).
float score_rank(const StreamContextState& ctx, double score) {
  const std::size_t n = static_cast<std::size_t>(ctx.confidence_arrivals.size());
  const float stored = static_cast<float>(-score);
  if (n == 0 || !std::isfinite(stored)) return 0.f;
  const float* begin = ctx.confidence_sorted.data();
  const float* above = std::upper_bound(begin, begin + n, stored);
  return static_cast<float>(static_cast<double>(begin + n - above) / static_cast<double>(n));
}

void record_score(StreamContextState& ctx, double score) {
  const float value = static_cast<float>(-score);
  if (!std::isfinite(value)) return;
  float* sorted = ctx.confidence_sorted.data();
  std::size_t n = static_cast<std::size_t>(ctx.confidence_arrivals.size());
  if (n == ctx.confidence_arrivals.capacity()) {
    // Forget the oldest (one equal value is removed).
    const float oldest = ctx.confidence_arrivals[ctx.confidence_arrivals.first()];
    float* at = std::lower_bound(sorted, sorted + n, oldest);
    std::memmove(at, at + 1, static_cast<std::size_t>(sorted + n - at - 1) * sizeof(float));
    --n;
  }
  float* at = std::upper_bound(sorted, sorted + n, value);
  std::memmove(at + 1, at, static_cast<std::size_t>(sorted + n - at) * sizeof(float));
  *at = value;
  ctx.confidence_arrivals.push_back() = value;
}

}  // namespace labanseg::stream_detail
