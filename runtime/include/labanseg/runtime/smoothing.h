// Gaussian smoothing and local minima of 1-D signals: the one implementation the offline
// segmentation (authoring's limb_signals and lma decoder) and the stream segmenter share, so both
// find the same boundaries. Templates over the sample type: the end-effector speed is smoothed in
// double, the candidate scores in float. Indices are samples (30 Hz classifier frames in every
// caller). No allocation except in gaussian_smooth (its kernel).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "labanseg/runtime/span.h"

namespace labanseg {

namespace smoothing_detail {
// Keeps a parameter out of template argument deduction (std::type_identity before C++20): the
// sample type comes from the spans, a sigma of another floating type converts to it.
template <typename T>
struct NoDeduce {
  using type = T;
};
}  // namespace smoothing_detail

// The kernel radius ceil(3 sigma) in samples; 0 for sigma <= 0.
template <typename T>
int gaussian_radius(T sigma) {
  return sigma > T(0) ? static_cast<int>(std::ceil(T(3) * sigma)) : 0;
}

// The 2 radius + 1 unnormalised weights exp(-k^2 / 2 sigma^2), k = -radius .. radius (the single
// weight 1 for sigma <= 0). Leaves `kernel` alone when its size is not 2 gaussian_radius + 1.
template <typename T>
void gaussian_kernel(typename smoothing_detail::NoDeduce<T>::type sigma, Span<T> kernel) {
  const int radius = gaussian_radius(sigma);
  if (kernel.size() != static_cast<std::size_t>(2 * radius + 1)) return;
  if (radius == 0) {
    kernel[0] = T(1);
    return;
  }
  for (int k = -radius; k <= radius; ++k) {
    kernel[static_cast<std::size_t>(k + radius)] =
        std::exp(T(-0.5) * static_cast<T>(k * k) / (sigma * sigma));
  }
}

// Sample i of the smoothed signal of `n` samples read as sample(j): the kernel-weighted mean of
// the non-NaN samples within the radius (samples outside [0, n) are absent, the weights left
// renormalise), accumulated in double in the order k = -radius .. radius; NaN when sample(i) is
// NaN. This form serves signals kept in ring buffers (the stream segmenter).
template <typename T, typename SampleAt>
T gaussian_smooth_at(SampleAt sample, long long i, long long n, Span<const T> kernel) {
  const T centre = sample(i);
  if (std::isnan(centre)) return centre;
  const int radius = static_cast<int>(kernel.size() / 2);
  double sum = 0.0, weight = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    const long long j = i + k;
    if (j < 0 || j >= n) continue;
    const T value = sample(j);
    if (std::isnan(value)) continue;
    const T w = kernel[static_cast<std::size_t>(k + radius)];
    sum += static_cast<double>(w) * static_cast<double>(value);
    weight += static_cast<double>(w);
  }
  return static_cast<T>(sum / weight);
}

// The same over a span: sample i of `in` smoothed (NaN past the end).
template <typename T>
T gaussian_smooth_at(Span<const T> in, std::size_t i, Span<const T> kernel) {
  if (i >= in.size()) return std::numeric_limits<T>::quiet_NaN();
  return gaussian_smooth_at<T>([in](long long j) { return in[static_cast<std::size_t>(j)]; },
                               static_cast<long long>(i), static_cast<long long>(in.size()),
                               kernel);
}

// Gaussian smoothing that skips NaN samples (normalised convolution); NaN stays NaN; sigma <= 0
// copies. Writes min(in.size(), out.size()) samples.
template <typename T>
void gaussian_smooth(Span<const T> in, typename smoothing_detail::NoDeduce<T>::type sigma,
                     Span<T> out) {
  const std::size_t n = in.size() < out.size() ? in.size() : out.size();
  std::vector<T> kernel(static_cast<std::size_t>(2 * gaussian_radius(sigma) + 1));
  gaussian_kernel<T>(sigma, Span<T>(kernel.data(), kernel.size()));
  const Span<const T> input = in.subspan(0, n);
  const Span<const T> weights(kernel.data(), kernel.size());
  for (std::size_t i = 0; i < n; ++i) out[i] = gaussian_smooth_at<T>(input, i, weights);
}

// Local minima of a signal fed one sample at a time: sample p is a minimum when it is lower than
// sample p - 1 and the first later sample with another value is higher (a flat bottom counts
// once, at its first sample; the first and last samples never count; NaN is never lower or
// higher). Offline callers feed a whole signal; the stream feeds samples as they become final.
class LocalMinimaTracker {
 public:
  // Feeds the next sample (`index` increasing by one from 0). Returns the index of the minimum this
  // sample confirms, or -1.
  template <typename T>
  long long push(long long index, T value) {
    const double v = static_cast<double>(value);
    long long confirmed = -1;
    if (has_candidate_ && v != candidate_value_) {
      has_candidate_ = false;
      if (v > candidate_value_) confirmed = candidate_;
    }
    if (index >= 1 && v < previous_) {
      has_candidate_ = true;
      candidate_ = index;
      candidate_value_ = v;
    }
    previous_ = v;
    return confirmed;
  }
  // A sample that may still become a minimum (lower than the one before it, no higher sample
  // seen since): everything before it is decided.
  bool has_candidate() const { return has_candidate_; }
  long long candidate() const { return candidate_; }
  double candidate_value() const { return candidate_value_; }

 private:
  bool has_candidate_ = false;
  long long candidate_ = 0;
  double candidate_value_ = 0.0;
  double previous_ = std::numeric_limits<double>::quiet_NaN();
};

// Every local minimum of `signal` (LocalMinimaTracker's rule), in order.
template <typename T>
std::vector<int> local_minima(Span<const T> signal) {
  std::vector<int> minima;
  LocalMinimaTracker tracker;
  for (std::size_t i = 0; i < signal.size(); ++i) {
    const long long m = tracker.push(static_cast<long long>(i), signal[i]);
    if (m >= 0) minima.push_back(static_cast<int>(m));
  }
  return minima;
}

}  // namespace labanseg
