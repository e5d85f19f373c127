#include "labanseg/authoring/segmentation/limb_signals.h"

#include <cmath>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/runtime/smoothing.h"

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
  std::vector<LimbFrame> out = limb_track_of(tracks, limb);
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
  std::vector<double> smooth(n);
  gaussian_smooth<double>(Span<const double>(speed), sigma_s * fps, Span<double>(smooth));
  return smooth;
}

std::vector<int> local_minima(const std::vector<double>& signal) {
  return local_minima(Span<const double>(signal));
}

}  // namespace labanseg
