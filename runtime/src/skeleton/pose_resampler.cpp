#include "labanseg/runtime/pose_resampler.h"

#include <cmath>

namespace labanseg {

int PoseResampler::push(double time_s, const RolePose& pose, Span<RolePose> out) {
  if (!std::isfinite(time_s)) return -1;
  int written = 0;
  if (!has_previous_) {
    has_previous_ = true;
    t0_ = previous_time_ = time_s;
    previous_ = pose;
    next_tick_ = 1;
    if (!out.empty()) out[written++] = pose;
    return written;
  }
  if (!(time_s > previous_time_)) return -1;
  // Small tolerance so a tick that lands on an input timestamp is not lost to rounding.
  constexpr double kEpsilonS = 1e-9;
  for (;;) {
    const double tick = t0_ + static_cast<double>(next_tick_) / out_fps_;
    if (tick > time_s + kEpsilonS) break;
    const double u = (tick - previous_time_) / (time_s - previous_time_);
    const float w = static_cast<float>(u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u));
    if (static_cast<std::size_t>(written) < out.size()) {
      RolePose& o = out[static_cast<std::size_t>(written)];
      for (int r = 0; r < kRoleCount; ++r) {
        o.p[r] = previous_.p[r] * (1.f - w) + pose.p[r] * w;
      }
      ++written;
    }
    ++next_tick_;
  }
  previous_time_ = time_s;
  previous_ = pose;
  return written;
}

int resampled_frame_count(int native_frames, double native_fps, double out_fps) {
  if (native_frames <= 0 || !(native_fps > 0.0)) return 0;
  const double duration = static_cast<double>(native_frames - 1) / native_fps;
  return static_cast<int>(std::floor(duration * out_fps + 1e-9)) + 1;
}

}  // namespace labanseg
