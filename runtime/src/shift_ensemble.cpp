#include "labanseg/runtime/shift_ensemble.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <unordered_map>

#include <Eigen/Core>

namespace labanseg {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The frame ranges every classifier of every candidate reads, each once, and for each
// (candidate, shift) the row of its range.
struct RangeTable {
  std::vector<CandidateSpan> ranges;
  std::vector<std::int32_t> row_of;  // candidates x shifts
};

RangeTable collect_ranges(Span<const CandidateSpan> candidates, int max_shift) {
  RangeTable table;
  const int side = 2 * max_shift + 1;
  const std::size_t shifts = static_cast<std::size_t>(side * side);
  table.row_of.resize(candidates.size() * shifts);
  std::unordered_map<std::uint64_t, std::int32_t> index;
  index.reserve(candidates.size() * 4);
  auto key = [](int first, int last) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(first)) << 32) |
           static_cast<std::uint32_t>(last);
  };
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    for (int i = -max_shift; i <= max_shift; ++i) {
      for (int j = -max_shift; j <= max_shift; ++j) {
        const int first = candidates[c].first + i, last = candidates[c].last + j;
        const auto [it, inserted] =
            index.emplace(key(first, last), static_cast<std::int32_t>(table.ranges.size()));
        if (inserted) table.ranges.push_back(CandidateSpan{first, last});
        table.row_of[c * shifts + static_cast<std::size_t>(effort_shift_index(i, j, max_shift))] =
            it->second;
      }
    }
  }
  return table;
}

bool ranges_fit(const FeatureBank& bank, Span<const CandidateSpan> candidates, int max_shift) {
  for (const CandidateSpan& c : candidates) {
    if (c.last - c.first < 1 + 2 * max_shift) return false;  // every shifted range >= 2 frames
    if (c.first - max_shift < -bank.pad_frames()) return false;
    if (c.last + max_shift > bank.frame_count() - 1 + bank.pad_frames()) return false;
  }
  return true;
}

// Features (the model's inputs) of every range, row-major ranges x U.
Status range_features(const EffortModel& model, const FeatureBank& bank,
                      const std::vector<CandidateSpan>& ranges, int threads, RowMatrix& out) {
  const int u = model.input_count();
  out.resize(static_cast<Eigen::Index>(ranges.size()), u);
  std::vector<int> indices(model.input_features().begin(), model.input_features().end());
  std::vector<Status> status(static_cast<std::size_t>(threads), Status::kOk);
  auto work = [&](int t) {
    for (std::size_t r = static_cast<std::size_t>(t); r < ranges.size(); r += static_cast<std::size_t>(threads)) {
      const Status s = bank.evaluate_selected(
          ranges[r].first, ranges[r].last, Span<const int>(indices.data(), indices.size()),
          Span<float>(out.row(static_cast<Eigen::Index>(r)).data(), static_cast<std::size_t>(u)));
      if (s != Status::kOk) status[static_cast<std::size_t>(t)] = s;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (Status s : status) {
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}

void standardise(const EffortStandardizer& z, RowMatrix& rows) {
  const Eigen::Map<const Eigen::RowVectorXf> mean(z.mean.data(), static_cast<Eigen::Index>(z.mean.size()));
  const Eigen::Map<const Eigen::RowVectorXf> scale(z.scale.data(), static_cast<Eigen::Index>(z.scale.size()));
  rows = ((rows.rowwise() - mean).array().rowwise() * scale.array()).matrix();
}

using RowMap = Eigen::Map<RowMatrix>;
using ConstRowMap = Eigen::Map<const RowMatrix>;

}  // namespace

std::size_t shift_rows_scratch_size(const EffortModel& model, int count) {
  if (model.empty() || count < 1) return 0;
  std::size_t max_k = 0, max_h = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    max_k = std::max(max_k, model.factor_inputs(factor).size());
    max_h = std::max(max_h, static_cast<std::size_t>(model.hidden_count(factor)));
  }
  return static_cast<std::size_t>(count) * (max_k + max_h);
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
  std::size_t max_k = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    max_k = std::max(max_k, model.factor_inputs(static_cast<EffortFactor>(f)).size());
  }
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    const Span<const std::int32_t> inputs = model.factor_inputs(factor);
    const EffortNetView net = model.net(factor, shift);
    const int k = net.inputs;
    RowMap gathered(scratch.data(), count, k);
    for (int c = 0; c < count; ++c) {
      const float* src = rows.data() + static_cast<std::size_t>(row_index[static_cast<std::size_t>(c) * index_stride]) * u;
      float* dst = gathered.row(c).data();
      for (int q = 0; q < k; ++q) dst[q] = src[inputs[static_cast<std::size_t>(q)]];
    }
    RowMap hidden(scratch.data() + static_cast<std::size_t>(count) * max_k, count, net.hidden);
    const ConstRowMap w1(net.w1.data(), net.hidden, k);
    const Eigen::Map<const Eigen::RowVectorXf> b1(net.b1.data(), net.hidden);
    const ConstRowMap w2(net.w2.data(), kEffortElementCount, net.hidden);
    hidden.noalias() = gathered.lazyProduct(w1.transpose());
    hidden.rowwise() += b1;
    hidden = (1.f / (1.f + (-hidden.array()).exp())).matrix();
    for (int c = 0; c < count; ++c) {
      float* o = out.data() + static_cast<std::size_t>(c) * kEffortOutputCount + f * kEffortElementCount;
      for (int e = 0; e < kEffortElementCount; ++e) {
        const float acc = net.b2[static_cast<std::size_t>(e)] + hidden.row(c).dot(w2.row(e));
        o[e] = 1.f / (1.f + std::exp(-acc));
      }
    }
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

Status candidate_standardizer(const EffortModel& model, const FeatureBank& bank,
                              Span<const CandidateSpan> candidates, EffortStandardizer& out) {
  if (model.empty() || candidates.empty()) return Status::kInvalidArgument;
  std::vector<CandidateSpan> ranges(candidates.begin(), candidates.end());
  RowMatrix features;
  const Status s = range_features(model, bank, ranges, 1, features);
  if (s != Status::kOk) return s;
  return out.compute(Span<const float>(features.data(), static_cast<std::size_t>(features.size())),
                     static_cast<int>(ranges.size()), model.input_count());
}

Status evaluate_shift_ensemble(const EffortModel& model, const FeatureBank& bank,
                               Span<const CandidateSpan> candidates, const EnsembleOptions& options,
                               EnsembleResult& out) {
  if (model.empty() || options.threads < 1 || options.chunk_candidates < 1) return Status::kInvalidArgument;
  const Status bank_status = model.check_feature_bank();
  if (bank_status != Status::kOk) return bank_status;
  const int s = model.max_shift();
  if (!ranges_fit(bank, candidates, s)) return Status::kInvalidArgument;
  const std::size_t n = candidates.size();
  out.deviation.assign(n, 0.f);
  out.mean_outputs.assign(n * kEffortOutputCount, 0.f);
  out.unshifted.assign(n * kEffortOutputCount, 0.f);
  out.label_agreement.assign(n, 0.f);
  if (n == 0) return Status::kOk;

  // Standardisation first, so every range's features are standardised once.
  EffortStandardizer z;
  const bool over_candidates =
      options.standardization == EnsembleStandardization::kCandidates ||
      (options.standardization == EnsembleStandardization::kModelDefault &&
       model.standardization() == EffortStandardization::kPerGroup);
  Status status = over_candidates ? candidate_standardizer(model, bank, candidates, z)
                                  : z.set(model.training_mean(), model.training_std());
  if (status != Status::kOk) return status;

  const RangeTable table = collect_ranges(candidates, s);
  RowMatrix features;
  status = range_features(model, bank, table.ranges, options.threads, features);
  if (status != Status::kOk) return status;
  standardise(z, features);

  const int shifts = model.shift_count();
  const std::size_t chunk = static_cast<std::size_t>(options.chunk_candidates);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const Span<const float> rows(features.data(), static_cast<std::size_t>(features.size()));
  std::vector<Status> worker_status(static_cast<std::size_t>(options.threads), Status::kOk);
  auto work = [&](int t) {
    std::vector<float> scratch(shift_rows_scratch_size(model, options.chunk_candidates));
    std::vector<float> output12;  // chunk x 12, one shift
    std::vector<float> all;       // chunk x shifts x 12
    for (std::size_t q = static_cast<std::size_t>(t); q < chunks; q += static_cast<std::size_t>(options.threads)) {
      const std::size_t c0 = q * chunk, c1 = std::min(n, c0 + chunk);
      const int m = static_cast<int>(c1 - c0);
      const std::size_t per_candidate = static_cast<std::size_t>(shifts) * kEffortOutputCount;
      all.assign(static_cast<std::size_t>(m) * per_candidate, 0.f);
      output12.resize(static_cast<std::size_t>(m) * kEffortOutputCount);
      for (int k = 0; k < shifts; ++k) {
        const Status st = evaluate_shift_rows(
            model, k, rows, &table.row_of[c0 * static_cast<std::size_t>(shifts) + static_cast<std::size_t>(k)],
            static_cast<std::size_t>(shifts), m, Span<float>(output12), Span<float>(scratch));
        if (st != Status::kOk) {
          worker_status[static_cast<std::size_t>(t)] = st;
          return;
        }
        for (int c = 0; c < m; ++c) {
          std::copy(&output12[static_cast<std::size_t>(c) * kEffortOutputCount],
                    &output12[static_cast<std::size_t>(c + 1) * kEffortOutputCount],
                    &all[static_cast<std::size_t>(c) * per_candidate + static_cast<std::size_t>(k) * kEffortOutputCount]);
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
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < options.threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (Status st : worker_status) {
    if (st != Status::kOk) return st;
  }
  return Status::kOk;
}

}  // namespace labanseg
