// Evaluating an EffortModel: one classifier on one vector, or every shift classifier on many
// vectors as matrix products. Eigen stays private to this file. Products use Eigen's
// coefficient-based (lazy) kernel, which never allocates, so evaluation is allocation-free.
#include <cmath>

#include <Eigen/Core>

#include "labanseg/runtime/effort_model.h"

namespace labanseg {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstRowMap = Eigen::Map<const RowMatrix>;
using RowMap = Eigen::Map<RowMatrix>;

inline float sigmoid(float x) {
  return 1.f / (1.f + std::exp(-x));
}

}  // namespace

std::size_t EffortModel::scratch_size(int vectors) const {
  if (vectors < 1 || empty()) return 0;
  std::size_t max_k = 0, max_h = 0;
  for (const FactorNets& n : factors_) {
    max_k = n.inputs.size() > max_k ? n.inputs.size() : max_k;
    max_h = static_cast<std::size_t>(n.hidden) > max_h ? static_cast<std::size_t>(n.hidden) : max_h;
  }
  const std::size_t v = static_cast<std::size_t>(vectors);
  const std::size_t shifts = vectors == 1 ? 1 : static_cast<std::size_t>(shift_count());
  return v * (max_k + shifts * max_h);
}

Status EffortModel::evaluate(int shift, Span<const float> x, Span<float> out12,
                             Span<float> scratch) const {
  if (empty() || shift < 0 || shift >= shift_count() ||
      x.size() != static_cast<std::size_t>(input_count_) || out12.size() != kEffortOutputCount) {
    return Status::kInvalidArgument;
  }
  if (scratch.size() < scratch_size(1)) return Status::kBufferTooSmall;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const FactorNets& n = factors_[f];
    const int k = static_cast<int>(n.inputs.size());
    const int h = n.hidden;
    float* xf = scratch.data();
    float* hid = scratch.data() + k;
    for (int i = 0; i < k; ++i) xf[i] = x[static_cast<std::size_t>(n.inputs[i])];
    const std::size_t s = static_cast<std::size_t>(shift);
    const float* w1 = n.w1.data() + s * static_cast<std::size_t>(h * k);
    const float* b1 = n.b1.data() + s * static_cast<std::size_t>(h);
    const float* w2 = n.w2.data() + s * static_cast<std::size_t>(3 * h);
    const float* b2 = n.b2.data() + s * 3;
    for (int j = 0; j < h; ++j) {
      float acc = b1[j];
      for (int i = 0; i < k; ++i) acc += w1[j * k + i] * xf[i];
      hid[j] = sigmoid(acc);
    }
    for (int e = 0; e < kEffortElementCount; ++e) {
      float acc = b2[e];
      for (int j = 0; j < h; ++j) acc += w2[e * h + j] * hid[j];
      out12[static_cast<std::size_t>(f * kEffortElementCount + e)] = sigmoid(acc);
    }
  }
  return Status::kOk;
}

Status EffortModel::evaluate_all_shifts(Span<const float> rows, int count, Span<float> out,
                                        Span<float> scratch) const {
  if (empty() || count < 1) return Status::kInvalidArgument;
  const std::size_t u = static_cast<std::size_t>(input_count_);
  const std::size_t n = static_cast<std::size_t>(count);
  const std::size_t shifts = static_cast<std::size_t>(shift_count());
  if (rows.size() != n * u || out.size() != n * shifts * kEffortOutputCount) {
    return Status::kInvalidArgument;
  }
  if (scratch.size() < scratch_size(count)) return Status::kBufferTooSmall;

  const ConstRowMap x(rows.data(), count, input_count_);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const FactorNets& nets = factors_[f];
    const int k = static_cast<int>(nets.inputs.size());
    const int h = nets.hidden;
    const int sh = static_cast<int>(shifts) * h;
    RowMap xf(scratch.data(), count, k);
    for (int i = 0; i < k; ++i) xf.col(i) = x.col(nets.inputs[static_cast<std::size_t>(i)]);
    RowMap hidden(scratch.data() + n * static_cast<std::size_t>(k), count, sh);
    const ConstRowMap w1(nets.w1.data(), sh, k);
    const Eigen::Map<const Eigen::RowVectorXf> b1(nets.b1.data(), sh);
    hidden.noalias() = xf.lazyProduct(w1.transpose());
    hidden.rowwise() += b1;
    hidden = (1.f + (-hidden.array()).exp()).inverse().matrix();
    for (std::size_t s = 0; s < shifts; ++s) {
      const ConstRowMap w2(nets.w2.data() + s * 3 * static_cast<std::size_t>(h), 3, h);
      const float* b2 = nets.b2.data() + s * 3;
      const auto block = hidden.middleCols(static_cast<Eigen::Index>(s) * h, h);
      for (std::size_t v = 0; v < n; ++v) {
        float* o = out.data() + (v * shifts + s) * kEffortOutputCount + f * kEffortElementCount;
        for (int e = 0; e < kEffortElementCount; ++e) {
          const float acc = b2[e] + block.row(static_cast<Eigen::Index>(v)).dot(w2.row(e));
          o[e] = sigmoid(acc);
        }
      }
    }
  }
  return Status::kOk;
}

}  // namespace labanseg
