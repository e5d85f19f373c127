// The shift ensemble of the stream segmenter: for each candidate [a, b] of a new boundary b,
// the features of the (2s+1)^2 shifted ranges, standardised, through the model's shift
// classifiers, and Eq. 1-2 — with the functions evaluate_shift_ensemble() uses
// (FeatureBank::evaluate_selected, EffortStandardizer::apply, evaluate_shift_rows,
// ensemble_deviation), so the numbers are the offline ones.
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
namespace {

// kRunning: folds the unshifted window's raw features into the running mean and spread
// (Welford, double) and, once enough candidates were seen, uses them as the standardiser
// (EffortStandardizer::compute's population std and its min_std rule).
void update_running_standardizer(StreamContextState& ctx, const float* unshifted) {
  const StreamDefinition& def = *ctx.definition;
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  ++ctx.running_count;
  const double n = static_cast<double>(ctx.running_count);
  for (std::size_t i = 0; i < u; ++i) {
    const double x = unshifted[i];
    const double delta = x - ctx.running_mean[i];
    ctx.running_mean[i] += delta / n;
    ctx.running_m2[i] += delta * (x - ctx.running_mean[i]);
  }
  if (ctx.running_count < def.options.running_warmup_candidates) return;
  for (std::size_t i = 0; i < u; ++i) {
    const double sd = std::sqrt(std::max(0.0, ctx.running_m2[i] / n));
    ctx.standardizer.mean[i] = static_cast<float>(ctx.running_mean[i]);
    ctx.standardizer.scale[i] = sd > EffortStandardizer::kMinStd ? static_cast<float>(1.0 / sd) : 0.f;
  }
}

// Evaluates candidate [a, b] on the prepared bank whose frame 0 is stream frame `w0`. False when
// the bank refused a range (never expected: the window covers every range).
bool evaluate_candidate(StreamContextState& ctx, int w0, int a, int b, CandidateResult& out) {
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
    update_running_standardizer(ctx, ctx.rows.data() + static_cast<std::size_t>(def.model->unshifted_index()) * u);
  }
  ctx.standardizer.apply(Span<float>(ctx.rows), def.shift_count);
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
  return std::isfinite(out.deviation);
}

}  // namespace

void evaluate_boundary(StreamContextState& ctx, StreamLimbState& limb, long long position) {
  const StreamDefinition& def = *ctx.definition;
  Boundary& end = limb.boundaries[position];
  end.evaluated = true;
  const int b = end.frame;
  // Starts: earlier boundaries a with 20 <= b - a + 1 <= 100 (pruned_candidates()).
  long long first_start = position;
  while (first_start - 1 >= limb.boundaries.first() &&
         b - limb.boundaries[first_start - 1].frame + 1 <= kMaxSegmentFrames) {
    --first_start;
  }
  long long last_start = first_start - 1;  // inclusive; none yet
  for (long long p = first_start; p < position; ++p) {
    if (b - limb.boundaries[p].frame + 1 >= kMinSegmentFrames) last_start = p;
  }
  if (last_start < first_start) return;

  // The window: two frames beyond every shifted range, clamped to the stream and the ring.
  const int lag = def.feature_lag;
  const long long held_first = limb.samples.first();
  const long long last_frame = limb.frame_count - 1;
  while (first_start <= last_start) {
    const int a = limb.boundaries[first_start].frame;
    const long long w0 = std::max<long long>(0, a - lag);
    if (w0 >= held_first) break;
    ++ctx.stats.candidates_skipped;  // its frames left the ring (a stalled speed plateau)
    ++first_start;
  }
  if (last_start < first_start) return;
  const int w0 = static_cast<int>(std::max<long long>(0, limb.boundaries[first_start].frame - lag));
  const int w1 = static_cast<int>(std::min<long long>(last_frame, static_cast<long long>(b) + lag));
  const int frames = w1 - w0 + 1;
  if (frames > static_cast<int>(ctx.window.size())) {
    ctx.stats.candidates_skipped += static_cast<std::uint64_t>(last_start - first_start + 1);
    return;
  }
  for (int f = 0; f < frames; ++f) ctx.window[static_cast<std::size_t>(f)] = limb.samples[w0 + f].frame;
  if (ctx.bank.prepare(Span<const LimbFrame>(ctx.window.data(), static_cast<std::size_t>(frames)),
                       def.max_shift) != Status::kOk) {
    ctx.stats.candidates_skipped += static_cast<std::uint64_t>(last_start - first_start + 1);
    return;
  }
  for (long long p = first_start; p <= last_start; ++p) {
    Boundary& start = limb.boundaries[p];
    CandidateResult result;
    if (!evaluate_candidate(ctx, w0, start.frame, b, result)) {
      ++ctx.stats.candidates_skipped;
      continue;
    }
    ++ctx.stats.candidates_evaluated;
    start.start_sum += result.deviation;
    ++start.start_count;
    end.end_sum += result.deviation;
    ++end.end_count;
    record_deviation(ctx, result.deviation);
    limb.candidates.push_back() = result;
  }
}

float deviation_rank(const StreamContextState& ctx, float deviation) {
  const std::size_t n = static_cast<std::size_t>(ctx.confidence_arrivals.size());
  if (n == 0 || !std::isfinite(deviation)) return 0.f;
  const float* begin = ctx.confidence_sorted.data();
  const float* above = std::upper_bound(begin, begin + n, deviation);
  return static_cast<float>(static_cast<double>(begin + n - above) / static_cast<double>(n));
}

void record_deviation(StreamContextState& ctx, float deviation) {
  float* sorted = ctx.confidence_sorted.data();
  std::size_t n = static_cast<std::size_t>(ctx.confidence_arrivals.size());
  if (n == ctx.confidence_arrivals.capacity()) {
    // Forget the oldest deviation (one equal value is removed).
    const float oldest = ctx.confidence_arrivals[ctx.confidence_arrivals.first()];
    float* at = std::lower_bound(sorted, sorted + n, oldest);
    std::memmove(at, at + 1, static_cast<std::size_t>(sorted + n - at - 1) * sizeof(float));
    --n;
  }
  float* at = std::upper_bound(sorted, sorted + n, deviation);
  std::memmove(at + 1, at, static_cast<std::size_t>(sorted + n - at) * sizeof(float));
  *at = deviation;
  ctx.confidence_arrivals.push_back() = deviation;
}

}  // namespace labanseg::stream_detail
