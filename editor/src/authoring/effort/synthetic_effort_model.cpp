#include "labanseg/authoring/effort/synthetic_effort_model.h"

#include <algorithm>
#include <random>
#include <set>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/runtime/feature_bank.h"

namespace labanseg {

RawEffortModel synthetic_effort_model(const SyntheticModelShape& shape) {
  RawEffortModel raw;
  raw.bank_feature_count = FeatureBank::feature_count();
  raw.bank_signature = effort_bank_signature();
  raw.max_shift = shape.max_shift;
  raw.standardization = shape.standardization;
  raw.description = "synthetic random-weight model (tests and benchmarks only)";
  std::mt19937_64 rng(shape.seed);
  const int bank = raw.bank_feature_count;
  std::vector<std::vector<int>> chosen(kEffortFactorCount);
  std::set<int> all;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const int k = std::min(shape.inputs[static_cast<std::size_t>(f)], bank);
    for (int q = 0; q < k; ++q) {
      // Evenly spread, offset per factor so the factors overlap only partly.
      const int index = static_cast<int>((static_cast<long long>(q) * bank / k + f * 7) % bank);
      chosen[static_cast<std::size_t>(f)].push_back(index);
      all.insert(index);
    }
  }
  raw.input_features.assign(all.begin(), all.end());
  raw.training_mean.assign(all.size(), 0.f);
  raw.training_std.assign(all.size(), 1.f);
  const int shifts = effort_shift_count(shape.max_shift);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    auto& inputs = raw.factor_inputs[f];
    std::vector<int> sorted = chosen[static_cast<std::size_t>(f)];
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (int index : sorted) {
      inputs.push_back(static_cast<std::int32_t>(
          std::lower_bound(raw.input_features.begin(), raw.input_features.end(), index) - raw.input_features.begin()));
    }
    const int k = static_cast<int>(inputs.size());
    const int h = shape.hidden[static_cast<std::size_t>(f)];
    raw.hidden[f] = h;
    std::normal_distribution<float> weight(0.f, 1.f / std::sqrt(static_cast<float>(k)));
    for (int s = 0; s < shifts; ++s) {
      RawEffortNet net;
      net.inputs = k;
      net.hidden = h;
      net.w1.resize(static_cast<std::size_t>(h * k));
      net.b1.resize(static_cast<std::size_t>(h));
      net.w2.resize(static_cast<std::size_t>(3 * h));
      net.b2.resize(3);
      for (float& w : net.w1) w = weight(rng);
      for (float& w : net.b1) w = weight(rng);
      for (float& w : net.w2) w = weight(rng);
      for (float& w : net.b2) w = weight(rng);
      raw.nets[f].push_back(std::move(net));
    }
  }
  return raw;
}

EffortModel load_synthetic_effort_model(const SyntheticModelShape& shape) {
  const std::vector<std::uint8_t> bytes = serialize_effort_model(synthetic_effort_model(shape));
  EffortModel model;
  std::string message;
  if (EffortModel::load(Span<const std::uint8_t>(bytes.data(), bytes.size()), model, &message) != Status::kOk) {
    throw InputError("synthetic effort model: " + message);
  }
  return model;
}

}  // namespace labanseg
