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
  // two output arrays. Each feature's sums run over the vectors in order; features go in blocks
  // of kBlock with their sums on the stack, so each pass reads the rows in contiguous pieces
  // rather than one column at a time.
  constexpr std::size_t kBlock = 64;
  const std::size_t n = static_cast<std::size_t>(count);
  for (std::size_t i0 = 0; i0 < d; i0 += kBlock) {
    const std::size_t b = d - i0 < kBlock ? d - i0 : kBlock;
    double sum[kBlock] = {}, m[kBlock], sq[kBlock] = {};
    for (std::size_t v = 0; v < n; ++v) {
      const float* row = rows.data() + v * d + i0;
      for (std::size_t i = 0; i < b; ++i) sum[i] += row[i];
    }
    for (std::size_t i = 0; i < b; ++i) m[i] = sum[i] / count;
    for (std::size_t v = 0; v < n; ++v) {
      const float* row = rows.data() + v * d + i0;
      for (std::size_t i = 0; i < b; ++i) {
        const double e = row[i] - m[i];
        sq[i] += e * e;
      }
    }
    for (std::size_t i = 0; i < b; ++i) {
      const double sd = std::sqrt(sq[i] / count);
      mean[i0 + i] = static_cast<float>(m[i]);
      scale[i0 + i] = sd > min_std ? static_cast<float>(1.0 / sd) : 0.f;
    }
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
