#include "labanseg/runtime/large_page_allocator.h"
#include "labanseg/runtime/shift_ensemble.h"
#include "effort/net_kernel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <unordered_map>

namespace labanseg {
namespace {

// Runs work(0) on this thread and work(1) ... work(count - 1) on threads of their own, joins
// them, and returns the first status (in worker order) that is not kOk. count >= 1.
template <class Work>
Status run_workers(std::size_t count, const Work& work) {
  std::vector<Status> status(count, Status::kOk);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < count; ++t) pool.emplace_back([&status, &work, t] { status[t] = work(t); });
  status[0] = work(0);
  for (std::thread& th : pool) th.join();
  for (Status st : status) {
    if (st != Status::kOk) return st;
  }
  return Status::kOk;
}

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

// One 64-bit key per frame range (first, last): the chunk's dedupe map and the range cache.
std::uint64_t range_key(int first, int last) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(first)) << 32) | static_cast<std::uint32_t>(last);
}

// The frame ranges the classifiers of one chunk of candidates read, each once, and for each
// (candidate, shift) the row of its range. Reused across chunks (a worker's scratch), so after
// the first chunk nothing is allocated or page-faulted.
struct ChunkRanges {
  std::vector<CandidateSpan> ranges;
  std::vector<std::int32_t> row_of;  // chunk candidates x shifts
  std::vector<std::int32_t> grid;    // dedupe table over (first, last), -1 = no row yet
  std::unordered_map<std::uint64_t, std::int32_t> index;  // dedupe when the grid is too large
};

// Most grid cells (int32) a chunk may use before deduplicating through the hash map instead.
constexpr std::size_t kMaxGridCells = std::size_t{1} << 22;

void collect_chunk_ranges(Span<const CandidateSpan> chunk, int max_shift, ChunkRanges& out) {
  const int side = 2 * max_shift + 1;
  const std::size_t shifts = static_cast<std::size_t>(side * side);
  out.ranges.clear();
  out.row_of.resize(chunk.size() * shifts);
  int f0 = chunk[0].first, f1 = f0, l0 = chunk[0].last, l1 = l0;
  for (const CandidateSpan& c : chunk) {
    f0 = std::min(f0, c.first), f1 = std::max(f1, c.first);
    l0 = std::min(l0, c.last), l1 = std::max(l1, c.last);
  }
  f0 -= max_shift, l0 -= max_shift;
  const std::size_t width = static_cast<std::size_t>(l1 + max_shift - l0 + 1);
  const std::size_t cells = static_cast<std::size_t>(f1 + max_shift - f0 + 1) * width;
  const bool use_grid = cells <= kMaxGridCells;
  if (use_grid && out.grid.size() < cells) out.grid.resize(cells, -1);
  if (!use_grid) out.index.clear();
  for (std::size_t c = 0; c < chunk.size(); ++c) {
    for (int i = -max_shift; i <= max_shift; ++i) {
      for (int j = -max_shift; j <= max_shift; ++j) {
        const int first = chunk[c].first + i, last = chunk[c].last + j;
        std::int32_t row;
        if (use_grid) {
          std::int32_t& cell = out.grid[static_cast<std::size_t>(first - f0) * width +
                                        static_cast<std::size_t>(last - l0)];
          if (cell < 0) cell = static_cast<std::int32_t>(out.ranges.size()), out.ranges.push_back({first, last});
          row = cell;
        } else {
          const auto [it, inserted] =
              out.index.emplace(range_key(first, last), static_cast<std::int32_t>(out.ranges.size()));
          if (inserted) out.ranges.push_back({first, last});
          row = it->second;
        }
        out.row_of[c * shifts + static_cast<std::size_t>(effort_shift_index(i, j, max_shift))] = row;
      }
    }
  }
  if (use_grid) {  // leave the grid empty for the next chunk
    for (const CandidateSpan& r : out.ranges) {
      out.grid[static_cast<std::size_t>(r.first - f0) * width + static_cast<std::size_t>(r.last - l0)] = -1;
    }
  }
}

bool ranges_fit(const FeatureBank& bank, Span<const CandidateSpan> candidates, int max_shift) {
  for (const CandidateSpan& c : candidates) {
    if (c.last - c.first < 1 + 2 * max_shift) return false;  // every shifted range >= 2 frames
    if (c.first - max_shift < -bank.pad_frames()) return false;
    if (c.last + max_shift > bank.frame_count() - 1 + bank.pad_frames()) return false;
  }
  return true;
}

// The model's inputs of each range into `out` (row-major, ranges x plan.size()), standardised
// by `z` when given: z = (x - mean) * scale. With a cache, the rows it holds are read from it,
// and the others, computed, are also kept raw in `staging` for it.
Status range_features(const FeaturePlan& plan, const FeatureBank& bank, Span<const CandidateSpan> ranges,
                      const EffortStandardizer* z, float* out, const RangeFeatureCache* cache = nullptr,
                      RangeFeatureCache::Staging* staging = nullptr) {
  const std::size_t u = plan.size();
  for (std::size_t r = 0; r < ranges.size(); ++r) {
    float* row = out + r * u;
    const float* kept = cache != nullptr ? cache->find(ranges[r].first, ranges[r].last) : nullptr;
    if (kept == nullptr) {
      const Status s = bank.evaluate_plan(ranges[r].first, ranges[r].last, plan, Span<float>(row, u));
      if (s != Status::kOk) return s;
      if (staging != nullptr) std::copy(row, row + u, staging->add(ranges[r].first, ranges[r].last));
      kept = row;
    }
    if (z != nullptr) {
      for (std::size_t q = 0; q < u; ++q) row[q] = (kept[q] - z->mean[q]) * z->scale[q];
    } else if (kept != row) {
      std::copy(kept, kept + u, row);
    }
  }
  return Status::kOk;
}

// What the ensemble and fill_range_cache() need of their input: a model built for this feature
// bank (kVersionMismatch otherwise) and candidates whose shifted ranges fit the padded track.
Status check_candidates(const EffortModel& model, const FeatureBank& bank, Span<const CandidateSpan> candidates) {
  const Status bank_status = model.check_feature_bank();
  if (bank_status != Status::kOk) return bank_status;
  return ranges_fit(bank, candidates, model.max_shift()) ? Status::kOk : Status::kInvalidArgument;
}

Status model_plan(const EffortModel& model, FeaturePlan& plan) {
  const Span<const std::int32_t> features = model.input_features();
  std::vector<int> indices(features.begin(), features.end());
  return plan.build(Span<const int>(indices.data(), indices.size()));
}

// Sum of K_f over the factors: the width of a vector in the expanded layout, where factor f's
// inputs are contiguous (in factor_inputs() order) after those of the factors before it.
std::size_t expanded_width(const EffortModel& model) {
  std::size_t width = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) width += model.factor_inputs(static_cast<EffortFactor>(f)).size();
  return width;
}

// For each expanded position, its index into the U inputs.
std::vector<std::int32_t> expanded_inputs(const EffortModel& model) {
  std::vector<std::int32_t> out;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const Span<const std::int32_t> inputs = model.factor_inputs(static_cast<EffortFactor>(f));
    out.insert(out.end(), inputs.begin(), inputs.end());
  }
  return out;
}

// The plan of the expanded layout: expanded position i reads the model's input expanded[i].
Status expanded_plan(const EffortModel& model, const std::vector<std::int32_t>& expanded, FeaturePlan& plan) {
  std::vector<int> indices;
  for (std::int32_t q : expanded) indices.push_back(model.input_features()[static_cast<std::size_t>(q)]);
  return plan.build(Span<const int>(indices.data(), indices.size()));
}

}  // namespace

std::size_t shift_rows_scratch_size(const EffortModel& model, int count) {
  if (model.empty() || count < 1) return 0;
  return expanded_width(model) + detail::net_scratch_size(model);  // one vector at a time, whatever `count`
}

Status evaluate_shift_rows(const EffortModel& model, int shift, Span<const float> rows,
                           const std::int32_t* row_index, std::size_t index_stride, int count,
                           Span<float> out, Span<float> scratch) {
  const std::size_t u = static_cast<std::size_t>(model.input_count());
  if (model.empty() || shift < 0 || shift >= model.shift_count() || count < 0 ||
      (count > 0 && row_index == nullptr) ||
      out.size() != static_cast<std::size_t>(count) * kEffortOutputCount) {
    return Status::kInvalidArgument;
  }
  if (count == 0) return Status::kOk;
  if (scratch.size() < shift_rows_scratch_size(model, count)) return Status::kBufferTooSmall;
  const std::size_t row_count = rows.size() / u;
  for (int c = 0; c < count; ++c) {
    const std::int32_t r = row_index[static_cast<std::size_t>(c) * index_stride];
    if (r < 0 || static_cast<std::size_t>(r) >= row_count) return Status::kInvalidArgument;
  }
  float* x = scratch.data();
  float* net_scratch = scratch.data() + expanded_width(model);
  for (int c = 0; c < count; ++c) {
    const float* src = rows.data() + static_cast<std::size_t>(row_index[static_cast<std::size_t>(c) * index_stride]) * u;
    float* dst = x;
    for (int f = 0; f < kEffortFactorCount; ++f) {
      for (std::int32_t q : model.factor_inputs(static_cast<EffortFactor>(f))) *dst++ = src[q];
    }
    const float* xs[1] = {x};
    float* outs[1] = {out.data() + static_cast<std::size_t>(c) * kEffortOutputCount};
    detail::classify_batch(model, shift, xs, 1, outs, net_scratch);
  }
  return Status::kOk;
}

float ensemble_deviation(Span<const float> outputs, int shift_count, Span<float> mean12) {
  for (std::size_t e = 0; e < mean12.size(); ++e) mean12[e] = 0.f;
  if (shift_count < 1 || mean12.size() != kEffortOutputCount ||
      outputs.size() < static_cast<std::size_t>(shift_count) * kEffortOutputCount) {
    return 0.f;
  }
  const float* x = outputs.data();
  float mean[kEffortOutputCount] = {};
  for (int k = 0; k < shift_count; ++k) {
    for (int e = 0; e < kEffortOutputCount; ++e) mean[e] += x[k * kEffortOutputCount + e];
  }
  for (float& v : mean) v /= static_cast<float>(shift_count);
  double deviation = 0.0;
  for (int k = 0; k < shift_count; ++k) {
    for (int e = 0; e < kEffortOutputCount; ++e) deviation += std::abs(mean[e] - x[k * kEffortOutputCount + e]);
  }
  for (int e = 0; e < kEffortOutputCount; ++e) mean12[static_cast<std::size_t>(e)] = mean[e];
  return static_cast<float>(deviation / shift_count);
}

namespace {
int argmax3(const float* x) {
  int best = 0;
  if (x[1] > x[best]) best = 1;
  if (x[2] > x[best]) best = 2;
  return best;
}
}  // namespace

float ensemble_label_agreement(Span<const float> outputs, int shift_count, Span<const float> mean12) {
  if (shift_count < 1 || mean12.size() != kEffortOutputCount ||
      outputs.size() < static_cast<std::size_t>(shift_count) * kEffortOutputCount) {
    return 0.f;
  }
  int agree = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const int label = argmax3(mean12.data() + f * kEffortElementCount);
    for (int k = 0; k < shift_count; ++k) {
      agree += argmax3(outputs.data() + k * kEffortOutputCount + f * kEffortElementCount) == label ? 1 : 0;
    }
  }
  return static_cast<float>(agree) / static_cast<float>(shift_count * kEffortFactorCount);
}

namespace {

// Candidates per block of the standardiser's statistics: a block's features are a worker's
// reused scratch (this x the model's inputs floats), never the whole take's matrix.
constexpr std::size_t kStatisticsBlock = 256;

// candidate_standardizer() of `plan`'s features on `threads` threads, reading the rows `cache`
// holds. Population mean and std of every feature over the candidates' unshifted windows, in
// one pass: block by block, sums in double of x - x0 and (x - x0)^2, x0 the first candidate's
// features (a shift near the data, so the one-pass variance does not cancel), added up in
// block order whichever thread computed a block, so the result depends neither on the thread
// count nor on where a feature sits in the plan (a repeated feature gets the same statistics).
Status candidate_statistics(const FeaturePlan& plan, const FeatureBank& bank, Span<const CandidateSpan> candidates,
                            int threads, const RangeFeatureCache* cache, EffortStandardizer& out) {
  if (candidates.empty() || threads < 1) return Status::kInvalidArgument;
  const std::size_t u = plan.size(), n = candidates.size();
  std::vector<float> shift(u);
  const Status s = bank.evaluate_plan(candidates[0].first, candidates[0].last, plan, Span<float>(shift.data(), u));
  if (s != Status::kOk) return s;
  const std::size_t blocks = (n + kStatisticsBlock - 1) / kStatisticsBlock;
  std::vector<double> sums(blocks * 2 * u, 0.0);  // per block: u sums, then u sums of squares
  // One block's sums from its candidates' features (rows of u floats), in candidate order.
  auto add_block = [&](std::size_t q, const float* features, std::size_t count) {
    double* sum = &sums[q * 2 * u];
    double* square = sum + u;
    for (std::size_t c = 0; c < count; ++c) {
      const float* row = features + c * u;
      for (std::size_t i = 0; i < u; ++i) {
        const double d = static_cast<double>(row[i]) - shift[i];
        sum[i] += d;
        square[i] += d * d;
      }
    }
  };
  const std::size_t workers = static_cast<std::size_t>(threads);
  if (blocks < workers) {
    // Fewer blocks than threads (the pruned search: a few hundred candidates): every thread
    // computes a share of each block's features, then the block is summed as above.
    std::vector<float> features(kStatisticsBlock * u);
    for (std::size_t q = 0; q < blocks; ++q) {
      const std::size_t c0 = q * kStatisticsBlock, count = std::min(n, c0 + kStatisticsBlock) - c0;
      const std::size_t parts = std::min(workers, count);
      const Status st = run_workers(parts, [&](std::size_t t) {
        const std::size_t r0 = count * t / parts, r1 = count * (t + 1) / parts;
        return range_features(plan, bank, Span<const CandidateSpan>(candidates.data() + c0 + r0, r1 - r0), nullptr,
                              features.data() + r0 * u, cache);
      });
      if (st != Status::kOk) return st;
      add_block(q, features.data(), count);
    }
  } else {
    const Status st = run_workers(workers, [&](std::size_t t) {
      std::vector<float> features(kStatisticsBlock * u);
      for (std::size_t q = t; q < blocks; q += workers) {
        const std::size_t c0 = q * kStatisticsBlock, c1 = std::min(n, c0 + kStatisticsBlock);
        const Status bs = range_features(plan, bank, Span<const CandidateSpan>(candidates.data() + c0, c1 - c0),
                                         nullptr, features.data(), cache);
        if (bs != Status::kOk) return bs;
        add_block(q, features.data(), c1 - c0);
      }
      return Status::kOk;
    });
    if (st != Status::kOk) return st;
  }
  out.mean.assign(u, 0.f);
  out.scale.assign(u, 0.f);
  for (std::size_t i = 0; i < u; ++i) {
    double sum = 0.0, square = 0.0;
    for (std::size_t q = 0; q < blocks; ++q) sum += sums[q * 2 * u + i], square += sums[q * 2 * u + u + i];
    const double mean = sum / static_cast<double>(n);
    const double sd = std::sqrt(std::max(0.0, square / static_cast<double>(n) - mean * mean));
    out.mean[i] = static_cast<float>(shift[i] + mean);
    out.scale[i] = sd > EffortStandardizer::kMinStd ? static_cast<float>(1.0 / sd) : 0.f;
  }
  return Status::kOk;
}

}  // namespace

Status candidate_standardizer(const EffortModel& model, const FeatureBank& bank,
                              Span<const CandidateSpan> candidates, EffortStandardizer& out) {
  if (model.empty()) return Status::kInvalidArgument;
  FeaturePlan plan;
  const Status s = model_plan(model, plan);
  if (s != Status::kOk) return s;
  return candidate_statistics(plan, bank, candidates, 1, nullptr, out);
}

Status evaluate_shift_ensemble(const EffortModel& model, const FeatureBank& bank,
                               Span<const CandidateSpan> candidates, const EnsembleOptions& options,
                               EnsembleResult& out) {
  if (model.empty() || options.threads < 1 || options.chunk_candidates < 1) return Status::kInvalidArgument;
  const Status fit = check_candidates(model, bank, candidates);
  if (fit != Status::kOk) return fit;
  const int s = model.max_shift();
  const std::size_t n = candidates.size();
  out.deviation.assign(n, 0.f);
  out.mean_outputs.assign(n * kEffortOutputCount, 0.f);
  out.unshifted.assign(n * kEffortOutputCount, 0.f);
  out.label_agreement.assign(n, 0.f);
  if (n == 0) return Status::kOk;

  // Features in the expanded layout (each factor's inputs contiguous, so the nets read them
  // without a gather): the plan every range goes through, and the cache's row layout.
  const std::vector<std::int32_t> expanded = expanded_inputs(model);
  FeaturePlan plan;
  {
    const Status st = expanded_plan(model, expanded, plan);
    if (st != Status::kOk) return st;
  }
  if (options.cache != nullptr) options.cache->bind(bank.frame_count(), bank.pad_frames(), plan.size());

  // Standardisation first, so every range's features are standardised once: over the
  // candidates (statistics per expanded position, the same as candidate_standardizer()'s of
  // the input there) or with the training statistics of each position's input.
  EffortStandardizer ez;
  const bool over_candidates =
      options.standardization == EnsembleStandardization::kCandidates ||
      (options.standardization == EnsembleStandardization::kModelDefault &&
       model.standardization() == EffortStandardization::kPerGroup);
  if (over_candidates) {
    const Status st = candidate_statistics(plan, bank, candidates, options.threads, options.cache, ez);
    if (st != Status::kOk) return st;
    if (cancelled(options.cancel)) return Status::kCancelled;
  } else {
    EffortStandardizer z;
    const Status st = z.set(model.training_mean(), model.training_std());
    if (st != Status::kOk) return st;
    for (std::int32_t q : expanded) {
      ez.mean.push_back(z.mean[static_cast<std::size_t>(q)]);
      ez.scale.push_back(z.scale[static_cast<std::size_t>(q)]);
    }
  }

  // Blocks of candidates: a block's distinct ranges -> features, standardised -> every
  // classifier -> Eq. 1-2, so the feature matrix of all ranges is never materialised. Every
  // number depends only on its own range and candidate, so neither the block size (which
  // follows the thread count, for balance) nor the thread count changes any result.
  const int shifts = model.shift_count();
  const std::size_t threads = static_cast<std::size_t>(options.threads);
  const std::size_t chunk = std::min(static_cast<std::size_t>(options.chunk_candidates),
                                     std::max<std::size_t>(4, (n + 8 * threads - 1) / (8 * threads)));
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const std::size_t u = plan.size();
  std::vector<RangeFeatureCache::Staging> staged;
  if (options.cache != nullptr) {
    for (std::size_t t = 0; t < threads; ++t) staged.push_back(options.cache->staging());
  }
  // Chunks go to whichever worker is free (their costs differ); each writes only its own
  // candidates' results, so the order does not change them.
  std::atomic<std::size_t> next_chunk{0};
  auto work = [&](std::size_t t) {
    ChunkRanges table;
    // The block's ranges x width, standardised; grows (uninitialised: every row is written
    // before it is read), and is reused by the worker's blocks.
    std::vector<float, detail::UninitializedLargePageAllocator<float>> features;
    std::vector<float> net_scratch(detail::net_scratch_size(model));
    std::vector<float> all;  // chunk x shifts x 12
    for (std::size_t q = next_chunk++; q < chunks; q = next_chunk++) {
      if (cancelled(options.cancel)) return Status::kCancelled;
      const std::size_t c0 = q * chunk, c1 = std::min(n, c0 + chunk);
      const int m = static_cast<int>(c1 - c0);
      collect_chunk_ranges(Span<const CandidateSpan>(candidates.data() + c0, c1 - c0), s, table);
      if (features.size() < table.ranges.size() * u) features.resize(table.ranges.size() * u);
      const Status st = range_features(plan, bank, Span<const CandidateSpan>(table.ranges), &ez, features.data(),
                                       options.cache, staged.empty() ? nullptr : &staged[static_cast<std::size_t>(t)]);
      if (st != Status::kOk) return st;
      const std::size_t per_candidate = static_cast<std::size_t>(shifts) * kEffortOutputCount;
      all.resize(static_cast<std::size_t>(m) * per_candidate);
      // Classifier by classifier (its weights stay in L1), kNetBatch candidates per weight load.
      for (int k = 0; k < shifts; ++k) {
        for (int first = 0; first < m; first += detail::kNetBatch) {
          const int count = std::min(detail::kNetBatch, m - first);
          const float* xs[detail::kNetBatch];
          float* outs[detail::kNetBatch];
          for (int i = 0; i < count; ++i) {
            const std::size_t c = static_cast<std::size_t>(first + i);
            const std::size_t row = static_cast<std::size_t>(
                table.row_of[c * static_cast<std::size_t>(shifts) + static_cast<std::size_t>(k)]);
            xs[i] = features.data() + row * u;
            outs[i] = &all[c * per_candidate + static_cast<std::size_t>(k) * kEffortOutputCount];
          }
          detail::classify_batch(model, k, xs, count, outs, net_scratch.data());
        }
      }
      for (int c = 0; c < m; ++c) {
        const float* x = &all[static_cast<std::size_t>(c) * per_candidate];
        const std::size_t g = c0 + static_cast<std::size_t>(c);
        out.deviation[g] = ensemble_deviation(Span<const float>(x, per_candidate), shifts,
                                              Span<float>(&out.mean_outputs[g * kEffortOutputCount], kEffortOutputCount));
        out.label_agreement[g] = ensemble_label_agreement(
            Span<const float>(x, per_candidate), shifts,
            Span<const float>(&out.mean_outputs[g * kEffortOutputCount], kEffortOutputCount));
        std::copy(x + model.unshifted_index() * kEffortOutputCount,
                  x + (model.unshifted_index() + 1) * kEffortOutputCount, &out.unshifted[g * kEffortOutputCount]);
      }
    }
    return Status::kOk;
  };
  const Status worker_status = run_workers(threads, work);
  // Rows of finished blocks are whole, also when the call was cancelled between blocks.
  if (worker_status != Status::kOk && worker_status != Status::kCancelled) return worker_status;
  for (RangeFeatureCache::Staging& stage : staged) options.cache->adopt(std::move(stage));  // read-only while they ran
  return worker_status;
}

Status fill_range_cache(const EffortModel& model, const FeatureBank& bank, Span<const CandidateSpan> candidates,
                        int threads, RangeFeatureCache& cache, const std::atomic<bool>* cancel,
                        std::size_t* computed) {
  if (computed != nullptr) *computed = 0;
  if (model.empty() || threads < 1) return Status::kInvalidArgument;
  const Status fit = check_candidates(model, bank, candidates);
  if (fit != Status::kOk) return fit;
  const int s = model.max_shift();
  FeaturePlan plan;
  {
    const Status st = expanded_plan(model, expanded_inputs(model), plan);
    if (st != Status::kOk) return st;
  }
  cache.bind(bank.frame_count(), bank.pad_frames(), plan.size());
  const std::size_t u = plan.size();
  // Every distinct range the classifiers read that the cache lacks, as many as its budget has
  // room for (less a partly filled block per worker).
  std::vector<CandidateSpan> missing;
  if (!candidates.empty()) {
    ChunkRanges table;
    collect_chunk_ranges(candidates, s, table);
    for (const CandidateSpan& r : table.ranges) {
      if (cache.find(r.first, r.last) == nullptr) missing.push_back(r);
    }
  }
  const std::size_t parts = static_cast<std::size_t>(threads);
  const std::size_t room = cache.free_rows();
  const std::size_t reserve = parts * RangeFeatureCache::kBlockRows;
  missing.resize(std::min(missing.size(), room > reserve ? room - reserve : 0));
  // Blocks of 128 ranges (~1 ms), taken in turn by the workers; a cancelled call stops at the
  // next block and keeps what it computed.
  constexpr std::size_t kFillBlock = 128;
  const std::size_t blocks = (missing.size() + kFillBlock - 1) / kFillBlock;
  std::vector<RangeFeatureCache::Staging> staged;
  for (std::size_t t = 0; t < parts; ++t) staged.push_back(cache.staging());
  std::vector<std::size_t> count(parts, 0);
  std::atomic<std::size_t> next{0};
  const Status st = run_workers(std::max<std::size_t>(1, std::min(parts, blocks)), [&](std::size_t t) {
    for (std::size_t q = next++; q < blocks; q = next++) {
      if (cancelled(cancel)) return Status::kOk;
      const std::size_t r1 = std::min(missing.size(), (q + 1) * kFillBlock);
      for (std::size_t r = q * kFillBlock; r < r1; ++r) {
        float* row = staged[t].add(missing[r].first, missing[r].last);
        const Status rs = bank.evaluate_plan(missing[r].first, missing[r].last, plan, Span<float>(row, u));
        if (rs != Status::kOk) return rs;
        ++count[t];
      }
    }
    return Status::kOk;
  });
  if (st != Status::kOk) return st;  // nothing adopted: the staged rows are freed with `staged`
  for (RangeFeatureCache::Staging& stage : staged) cache.adopt(std::move(stage));
  if (computed != nullptr) {
    for (std::size_t c : count) *computed += c;
  }
  return Status::kOk;
}

// [SECTION] RangeFeatureCache

std::size_t RangeFeatureCache::block_bytes(std::size_t width) {
  return kBlockRows * width * sizeof(float);
}

void RangeFeatureCache::free_block(Block& b, std::size_t width) {
  if (b.rows != nullptr) detail::free_large(b.rows, block_bytes(width));
  b.rows = nullptr;
  b.keys.clear();
}

std::size_t RangeFeatureCache::bytes() const {
  return blocks_.size() * block_bytes(width_);
}

std::size_t RangeFeatureCache::free_rows() const {
  if (width_ == 0) return 0;
  const std::size_t most = max_bytes_ / block_bytes(width_);
  return most > blocks_.size() ? (most - blocks_.size()) * kBlockRows : 0;
}

void RangeFeatureCache::clear() {
  for (Block& b : blocks_) free_block(b, width_);
  blocks_.clear();
  index_.clear();
  std::fill(direct_.begin(), direct_.end(), nullptr);
  count_ = 0;
}

RangeFeatureCache::~RangeFeatureCache() {
  clear();
}

std::ptrdiff_t RangeFeatureCache::direct_index(int first, int last) const {
  const int f = first + pad_frames_, length = last - first;
  if (f < 0 || f >= direct_frames_ || length < 0 || length >= kDirectLengths) return -1;
  return static_cast<std::ptrdiff_t>(f) * kDirectLengths + length;
}

std::ptrdiff_t RangeFeatureCache::direct_index(std::uint64_t key) const {
  return direct_index(static_cast<std::int32_t>(key >> 32), static_cast<std::int32_t>(key & 0xffffffffu));
}

const float* RangeFeatureCache::find(int first, int last) const {
  const std::ptrdiff_t i = direct_index(first, last);
  if (i >= 0) return direct_[static_cast<std::size_t>(i)];
  const auto it = index_.find(range_key(first, last));
  return it == index_.end() ? nullptr : it->second;
}

void RangeFeatureCache::insert(std::uint64_t key, const float* row) {
  const std::ptrdiff_t i = direct_index(key);
  if (i >= 0) {
    const float*& cell = direct_[static_cast<std::size_t>(i)];
    if (cell == nullptr) cell = row, ++count_;
  } else if (index_.emplace(key, row).second) {
    ++count_;
  }
}

void RangeFeatureCache::erase_if_in(std::uint64_t key, const float* begin, const float* end) {
  const std::ptrdiff_t i = direct_index(key);
  if (i >= 0) {
    const float*& cell = direct_[static_cast<std::size_t>(i)];
    if (cell >= begin && cell < end) cell = nullptr, --count_;
    return;
  }
  const auto it = index_.find(key);
  if (it != index_.end() && it->second >= begin && it->second < end) index_.erase(it), --count_;
}

void RangeFeatureCache::bind(int frame_count, int pad_frames, std::size_t width) {
  if (frame_count == frame_count_ && pad_frames == pad_frames_ && width == width_) return;
  clear();
  frame_count_ = frame_count, pad_frames_ = pad_frames, width_ = width;
  // The direct table when it is small enough (a 38 s take at 30 Hz: 2.4 MB); else the map alone.
  const std::size_t frames = static_cast<std::size_t>(std::max(0, frame_count + 2 * pad_frames));
  const bool direct = frames * kDirectLengths * sizeof(const float*) <= kMaxDirectBytes;
  direct_frames_ = direct ? static_cast<int>(frames) : 0;
  direct_.assign(direct ? frames * kDirectLengths : 0, nullptr);
}

RangeFeatureCache::Staging RangeFeatureCache::staging() const {
  Staging s;
  s.width_ = width_;
  return s;
}

RangeFeatureCache::Staging::~Staging() {
  for (Block& b : blocks_) free_block(b, width_);
}

float* RangeFeatureCache::Staging::add(int first, int last) {
  if (blocks_.empty() || blocks_.back().keys.size() == kBlockRows) {
    Block b;
    b.rows = static_cast<float*>(detail::allocate_large(block_bytes(width_)));
    b.keys.reserve(kBlockRows);
    blocks_.push_back(std::move(b));
  }
  Block& b = blocks_.back();
  float* row = b.rows + b.keys.size() * width_;
  b.keys.push_back(range_key(first, last));
  return row;
}

void RangeFeatureCache::adopt(Staging&& staged) {
  if (staged.width_ != width_) return;  // staged for another binding: its destructor frees it
  for (Block& b : staged.blocks_) {
    for (std::size_t r = 0; r < b.keys.size(); ++r) insert(b.keys[r], b.rows + r * width_);
    blocks_.push_back(std::move(b));
  }
  staged.blocks_.clear();
  // Oldest blocks out while over the budget (a range dropped is one index entry pointing into
  // the block; an entry added later for the same range points elsewhere and stays).
  std::size_t drop = 0;
  while (blocks_.size() - drop > 1 && (blocks_.size() - drop) * block_bytes(width_) > max_bytes_) {
    Block& b = blocks_[drop++];
    const float* begin = b.rows;
    const float* end = b.rows + kBlockRows * width_;
    for (std::uint64_t k : b.keys) erase_if_in(k, begin, end);
    free_block(b, width_);
  }
  blocks_.erase(blocks_.begin(), blocks_.begin() + static_cast<std::ptrdiff_t>(drop));
}

}  // namespace labanseg
