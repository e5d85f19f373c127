#include "labanseg/authoring/segmentation/limb_signals.h"

#include <cmath>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

std::vector<Limb> selected_limbs(const BodyTracks& tracks, double limbs_param, double arm_param) {
  const long n = std::lround(limbs_param);
  const long arm = std::lround(arm_param);
  if (arm < 0 || arm > 2 || std::fabs(arm_param - static_cast<double>(arm)) > 1e-9) {
    throw InputError("parameter arm must be 0 (both), 1 (right) or 2 (left), got " +
                     std::to_string(arm_param));
  }
  std::vector<Limb> arms;
  if (arm != 2) arms.push_back(Limb::kRightArm);
  if (arm != 1) arms.push_back(Limb::kLeftArm);
  if (n == 2 && std::fabs(limbs_param - 2.0) < 1e-9) return arms;
  if (n == 4 && std::fabs(limbs_param - 4.0) < 1e-9) {
    if (!tracks.legs_mapped) {
      throw InputError(
          "limbs = 4 (arms and legs) needs hip, knee and ankle joints, and this take "
          "has no legs mapped; use limbs = 2");
    }
    arms.push_back(Limb::kRightLeg);
    arms.push_back(Limb::kLeftLeg);
    return arms;
  }
  throw InputError("parameter limbs must be 2 (arms) or 4 (arms and legs), got " +
                   std::to_string(limbs_param));
}

std::vector<LimbFrame> limb_frames(const BodyTracks& tracks, Limb limb) {
  const std::size_t n = tracks.body.size();
  std::vector<LimbFrame> out(n);
  limb_track(Span<const RolePose>(tracks.body), limb, Span<LimbFrame>(out));
  if (tracks.valid.size() != n) return out;
  std::size_t first_valid = 0;
  while (first_valid < n && tracks.valid[first_valid] == 0) ++first_valid;
  if (first_valid == n) return out;  // nothing valid: leave the frames as they are
  for (std::size_t f = 0; f < first_valid; ++f) out[f] = out[first_valid];
  for (std::size_t f = first_valid + 1; f < n; ++f) {
    if (tracks.valid[f] == 0) out[f] = out[f - 1];
  }
  return out;
}

std::vector<double> gaussian_smooth(const std::vector<double>& signal, double sigma_frames) {
  if (!(sigma_frames > 0.0) || signal.size() < 2) return signal;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_frames));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) {
    kernel[static_cast<std::size_t>(k + radius)] =
        std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  }
  const int n = static_cast<int>(signal.size());
  std::vector<double> out(signal.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, weight = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      const double w = kernel[static_cast<std::size_t>(k + radius)];
      sum += w * signal[static_cast<std::size_t>(j)];
      weight += w;
    }
    out[static_cast<std::size_t>(i)] = sum / weight;
  }
  return out;
}

std::vector<double> distal_speed(const std::vector<LimbFrame>& frames, double fps, double sigma_s) {
  const std::size_t n = frames.size();
  std::vector<double> speed(n, 0.0);
  if (n < 2) return speed;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == n ? n - 1 : i + 1;
    const double dt = static_cast<double>(b - a) / fps;
    const double v = static_cast<double>(length(frames[b].distal - frames[a].distal)) / dt;
    speed[i] = std::isfinite(v) ? v : 0.0;
  }
  return gaussian_smooth(speed, sigma_s * fps);
}

std::vector<int> local_minima(const std::vector<double>& signal) {
  std::vector<int> minima;
  const int n = static_cast<int>(signal.size());
  int i = 1;
  while (i < n - 1) {
    const double v = signal[static_cast<std::size_t>(i)];
    if (!(v < signal[static_cast<std::size_t>(i - 1)])) {
      ++i;
      continue;
    }
    int j = i;  // end of a flat run starting at i
    while (j + 1 < n && signal[static_cast<std::size_t>(j + 1)] == v) ++j;
    if (j + 1 < n && signal[static_cast<std::size_t>(j + 1)] > v) minima.push_back(i);
    i = j + 1;
  }
  return minima;
}

}  // namespace labanseg
