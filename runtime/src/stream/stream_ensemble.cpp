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

// Evaluates candidate [a, b] on the prepared bank whose frame 0 is stream frame `w0`: the
// ensemble's deviation and mean outputs, and the label agreement. False when the bank refused a
// range (never expected: the window covers every range).
bool evaluate_candidate(StreamContextState& ctx, int w0, int a, int b, ScoredCandidate& out, float& agreement,
                        RunningStandardizer& inputs) {
  const StreamDefinition& def = *ctx.definition;
  const int s = def.max_shift;
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  const Span<const int> features(def.features.data(), def.features.size());
  for (int i = -s; i <= s; ++i) {
    for (int j = -s; j <= s; ++j) {
      const std::size_t k = static_cast<std::size_t>(effort_shift_index(i, j, s));
      float* row = ctx.rows.data() + k * u;
      if (def.evaluate_all_features) {
        if (ctx.bank.evaluate(a + i - w0, b + j - w0, Span<float>(ctx.all_features)) != Status::kOk) return false;
        for (std::size_t q = 0; q < u; ++q) row[q] = ctx.all_features[static_cast<std::size_t>(def.features[q])];
      } else if (ctx.bank.evaluate_selected(a + i - w0, b + j - w0, features, Span<float>(row, u)) != Status::kOk) {
        return false;
      }
    }
  }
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
  out.start = a;
  out.end = b;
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
    terms[static_cast<int>(PairTerm::kEffortChange)] = effort_change_term_of(a.change, b.change, inside);
    terms[static_cast<int>(PairTerm::kEffortContrast)] = effort_contrast_term_of(c.mean12, a.before, b.after);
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
void window_effort(StreamContextState& ctx, const Boundary& end, int first, int last, float* out) {
  out[0] = std::nanf("");
  if (last - first + 1 < ctx.definition->effort_shortest) return;
  ScoredCandidate w;
  float agreement = 0.f;
  if (evaluate_candidate(ctx, end.w0, first, last, w, agreement, ctx.window_inputs)) {
    std::copy(w.mean12, w.mean12 + kEffortOutputCount, out);
  }
}

// First visit of a queued boundary b: its starts (earlier boundaries a with 20 <= b - a + 1 <=
// 100, pruned_candidates()), the feature window (two frames beyond every shifted range of the
// candidates and of b's Effort windows, clamped to the stream), the Effort windows. Returns how
// many ensemble evaluations it ran (the windows).
int begin_boundary(StreamContextState& ctx, int limb_index, long long position) {
  const StreamDefinition& def = *ctx.definition;
  StreamLimbState& limb = ctx.limbs[limb_index];
  Boundary& end = limb.boundaries[position];
  end.started = true;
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
  end.before[0] = end.after[0] = std::nanf("");
  end.change = std::nan("");
  end.w0 = static_cast<int>(std::max(window_start(first_start), held_first));
  end.frames = static_cast<int>(std::min<long long>(last_frame, static_cast<long long>(std::max(b, after1)) + lag)) - end.w0 + 1;
  if (end.frames > static_cast<int>(ctx.window.size()) || !prepare_window(ctx, limb_index, end)) {
    if (last_start >= first_start) ctx.stats.candidates_skipped += static_cast<std::uint64_t>(last_start - first_start + 1);
    end.last_start = first_start - 1;
    return 0;
  }
  if (def.effort_window == 0) return 0;
  if (std::max(0, before0 - lag) >= end.w0) window_effort(ctx, end, before0, b - 1, end.before);
  if (def.effort_after > 0) window_effort(ctx, end, b + 1, after1, end.after);
  end.change = effort_change_point(end.before, end.after);
  return 2;
}

}  // namespace

void evaluate_queue(StreamContextState& ctx, long long budget) {
  while (!ctx.queue.empty() && budget != 0) {
    const QueuedBoundary q = ctx.queue[ctx.queue.first()];
    StreamLimbState& limb = ctx.limbs[q.limb_index];
    if (!limb.boundaries.holds(q.position)) {  // left the ring while it waited
      ctx.queue.pop_front();
      continue;
    }
    Boundary& end = limb.boundaries[q.position];
    if (!end.started) {
      const int windows = begin_boundary(ctx, q.limb_index, q.position);
      if (budget > 0) budget = std::max<long long>(0, budget - windows);
    }
    bool ok = true;
    if (end.next_start <= end.last_start && !prepare_window(ctx, q.limb_index, end)) {
      ctx.stats.candidates_skipped += static_cast<std::uint64_t>(end.last_start - end.next_start + 1);
      ok = false;
    }
    for (; ok && end.next_start <= end.last_start && budget != 0; ++end.next_start) {
      if (budget > 0) --budget;
      if (!limb.boundaries.holds(end.next_start)) {
        ++ctx.stats.candidates_skipped;
        continue;
      }
      ScoredCandidate c;
      c.limb_index = q.limb_index;
      float agreement = 0.f;
      if (!evaluate_candidate(ctx, end.w0, limb.boundaries[end.next_start].frame, end.frame, c, agreement,
                              ctx.candidate_inputs)) {
        ++ctx.stats.candidates_skipped;
        continue;
      }
      ++ctx.stats.candidates_evaluated;
      score_candidate(ctx, limb, end.next_start, q.position, c, agreement);
      record_score(ctx, c.score);
      limb.candidates.push_back() = ctx.scored.end();
      ctx.scored.push_back() = c;
    }
    if (ok && end.next_start <= end.last_start) break;  // the budget ran out inside this boundary
    ctx.queue.pop_front();
    limb.next_to_evaluate = q.position + 1;
  }
  std::uint64_t waiting = 0;
  for (long long p = ctx.queue.first(); p < ctx.queue.end(); ++p) {
    const QueuedBoundary& q = ctx.queue[p];
    const StreamLimbState& limb = ctx.limbs[q.limb_index];
    if (!limb.boundaries.holds(q.position)) continue;
    const Boundary& b = limb.boundaries[q.position];
    waiting += b.started ? static_cast<std::uint64_t>(std::max<long long>(0, b.last_start - b.next_start + 1)) : 1;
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
