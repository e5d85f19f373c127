#include "labanseg/runtime/body_frame.h"

#include <algorithm>

namespace labanseg {

float pose_body_scale(const RolePose& w) {
  const float lengths[] = {
      length(w[JointRole::kLeftElbow] - w[JointRole::kLeftShoulder]),
      length(w[JointRole::kLeftWrist] - w[JointRole::kLeftElbow]),
      length(w[JointRole::kRightElbow] - w[JointRole::kRightShoulder]),
      length(w[JointRole::kRightWrist] - w[JointRole::kRightElbow]),
      length(w[JointRole::kLeftShoulder] - w[JointRole::kRightShoulder]),
  };
  float sum = 0.f;
  for (float l : lengths) {
    if (!std::isfinite(l) || l <= 0.f) return 0.f;
    sum += l;
  }
  return sum / static_cast<float>(sizeof(lengths) / sizeof(lengths[0]));
}

float take_body_scale(Span<const RolePose> poses, Span<float> scratch) {
  if (scratch.size() < poses.size()) return 0.f;
  std::size_t n = 0;
  for (const RolePose& pose : poses) {
    const float s = pose_body_scale(pose);
    if (s > 0.f) scratch[n++] = s;
  }
  if (n == 0) return 0.f;
  float* mid = scratch.data() + n / 2;
  std::nth_element(scratch.data(), mid, scratch.data() + n);
  return *mid;
}

float facing_angle(const RolePose& w, bool legs_mapped, FacingSource source, float fallback) {
  const bool use_hips = legs_mapped && source == FacingSource::kHipsIfMapped;
  const Vec3f lateral = use_hips ? w[JointRole::kLeftHip] - w[JointRole::kRightHip]
                                 : w[JointRole::kLeftShoulder] - w[JointRole::kRightShoulder];
  const float horizontal = std::sqrt(lateral.x * lateral.x + lateral.z * lateral.z);
  if (!(horizontal > 1e-6f) || !std::isfinite(horizontal)) return fallback;
  return std::atan2(lateral.z, lateral.x);
}

void to_body_frame(const RolePose& world, float angle, float scale, RolePose& body) {
  const float c = std::cos(angle), s = std::sin(angle);
  const float inv_scale = scale > 0.f ? 1.f / scale : 0.f;
  const Vec3f origin = world[JointRole::kSternum];
  for (int r = 0; r < kRoleCount; ++r) {
    const Vec3f d = world.p[r] - origin;
    // Rotation about +Y by -angle: x' = c x + s z, z' = -s x + c z.
    body.p[r] = Vec3f{c * d.x + s * d.z, d.y, -s * d.x + c * d.z} * inv_scale;
  }
}

void mirror_pose(const RolePose& body, RolePose& mirrored) {
  RolePose out;
  for (int r = 0; r < kRoleCount; ++r) {
    const JointRole other = mirrored_role(static_cast<JointRole>(r));
    const Vec3f p = body.p[r];
    out[other] = Vec3f{-p.x, p.y, p.z};
  }
  mirrored = out;
}

}  // namespace labanseg
