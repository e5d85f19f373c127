// EffortStandardizer: z-scores per input, learned over a set of vectors.
#include <cmath>

#include "labanseg/runtime/effort_model.h"

namespace labanseg {

Status EffortStandardizer::compute(Span<const float> rows, int count, int dim, float min_std) {
  if (count < 1 || dim < 1 ||
      rows.size() != static_cast<std::size_t>(count) * static_cast<std::size_t>(dim)) {
    return Status::kInvalidArgument;
  }
  const std::size_t d = static_cast<std::size_t>(dim);
  mean.assign(d, 0.f);
  scale.assign(d, 0.f);
  // Two passes in double: exact enough for thousands of vectors, no allocation beyond the
  // two output arrays.
  for (std::size_t i = 0; i < d; ++i) {
    double sum = 0.0;
    for (std::size_t v = 0; v < static_cast<std::size_t>(count); ++v) sum += rows[v * d + i];
    const double m = sum / count;
    double sq = 0.0;
    for (std::size_t v = 0; v < static_cast<std::size_t>(count); ++v) {
      const double e = rows[v * d + i] - m;
      sq += e * e;
    }
    const double sd = std::sqrt(sq / count);
    mean[i] = static_cast<float>(m);
    scale[i] = sd > min_std ? static_cast<float>(1.0 / sd) : 0.f;
  }
  return Status::kOk;
}

Status EffortStandardizer::set(Span<const float> mean_in, Span<const float> std_in, float min_std) {
  if (mean_in.size() != std_in.size() || mean_in.empty()) return Status::kInvalidArgument;
  mean.assign(mean_in.begin(), mean_in.end());
  scale.resize(std_in.size());
  for (std::size_t i = 0; i < std_in.size(); ++i) {
    scale[i] = std_in[i] > min_std ? 1.f / std_in[i] : 0.f;
  }
  return Status::kOk;
}

Status EffortStandardizer::apply(Span<float> rows, int count) const {
  const std::size_t d = mean.size();
  if (count < 0 || d == 0 || rows.size() != static_cast<std::size_t>(count) * d) {
    return Status::kInvalidArgument;
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(count); ++v) {
    float* x = rows.data() + v * d;
    for (std::size_t i = 0; i < d; ++i) x[i] = (x[i] - mean[i]) * scale[i];
  }
  return Status::kOk;
}

}  // namespace labanseg
