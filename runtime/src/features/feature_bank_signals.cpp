// Per-frame kinematic signals of a padded limb track (feature_bank_signals.h).
#include "feature_bank_signals.h"

#include <algorithm>
#include <cmath>

namespace labanseg::feature_bank_detail {
namespace {

constexpr double kH = 1.0 / kFramesPerSecond;

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
double norm(V3 a) {
  return std::sqrt(dot(a, a));
}
V3 to_v3(Vec3f a) {
  return {a.x, a.y, a.z};
}

// Central-difference stencils over a sequence read through `at(i)` (index-clamped by the
// caller); return units per second^k.
template <typename At>
double first_derivative(const At& at, int i) {
  return (at(i + 1) - at(i - 1)) / (2.0 * kH);
}
template <typename At>
double second_derivative(const At& at, int i) {
  return (at(i + 1) - 2.0 * at(i) + at(i - 1)) / (kH * kH);
}
template <typename At>
double third_derivative(const At& at, int i) {
  return (at(i + 2) - 2.0 * at(i + 1) + 2.0 * at(i - 1) - at(i - 2)) / (2.0 * kH * kH * kH);
}

// The angle at the middle joint between the bones to the proximal and distal joints.
double middle_angle(const double* pts) {
  const V3 prox{pts[0], pts[1], pts[2]};
  const V3 mid{pts[3], pts[4], pts[5]};
  const V3 dist{pts[6], pts[7], pts[8]};
  const V3 u = prox - mid;
  const V3 w = dist - mid;
  return std::atan2(norm(cross(u, w)), dot(u, w));
}

}  // namespace

void frame_points(const LimbFrame& frame, double* out) {
  const V3 prox = to_v3(frame.proximal);
  const V3 mid = to_v3(frame.middle);
  const V3 dist = to_v3(frame.distal);
  const V3 p[kPointCount] = {
      prox, mid, dist, to_v3(frame.head), to_v3(frame.pelvis), mid - prox, dist - mid, dist - prox};
  for (int k = 0; k < kPointCount; ++k) {
    out[3 * k + 0] = p[k].x;
    out[3 * k + 1] = p[k].y;
    out[3 * k + 2] = p[k].z;
  }
}

void compute_signals(Span<const LimbFrame> padded, double* points, double* values, double* scratch) {
  const int n = static_cast<int>(padded.size());
  constexpr int kStride = kPointCount * 3;
  for (int i = 0; i < n; ++i)
    frame_points(padded[static_cast<std::size_t>(i)], points + i * kStride);
  auto clamp_frame = [n](int i) { return std::min(std::max(i, 0), n - 1); };

  // Limb-level base signals, differentiated below.
  double* angle = scratch;
  double* extension = scratch + n;
  for (int i = 0; i < n; ++i) {
    const double* pts = points + i * kStride;
    angle[static_cast<std::size_t>(i)] = middle_angle(pts);
    const V3 reach{pts[21], pts[22], pts[23]};
    extension[static_cast<std::size_t>(i)] = norm(reach);
  }
  auto angle_at = [&](int i) { return angle[static_cast<std::size_t>(clamp_frame(i))]; };
  auto extension_at = [&](int i) { return extension[static_cast<std::size_t>(clamp_frame(i))]; };

  for (int i = 0; i < n; ++i) {
    double* out = values + static_cast<std::size_t>(i) * kChannelCount;
    V3 reach_velocity;
    for (int p = 0; p < kPointCount; ++p) {
      double sig3[4][3];  // position, velocity, acceleration, jerk
      for (int a = 0; a < 3; ++a) {
        auto at = [&](int k) { return points[clamp_frame(k) * kStride + 3 * p + a]; };
        sig3[0][a] = at(i);
        sig3[1][a] = first_derivative(at, i);
        sig3[2][a] = second_derivative(at, i);
        sig3[3][a] = third_derivative(at, i);
      }
      V3 sig[4];
      for (int s = 0; s < 4; ++s) sig[s] = {sig3[s][0], sig3[s][1], sig3[s][2]};
      const V3 vel = sig[1];
      const V3 acc = sig[2];
      double* ch = out + point_channel(p, 0);
      for (int s = 0; s < 4; ++s) {
        ch[4 * s + 0] = sig[s].x;
        ch[4 * s + 1] = sig[s].y;
        ch[4 * s + 2] = sig[s].z;
        ch[4 * s + 3] = norm(sig[s]);
      }
      const double speed2 = dot(vel, vel);
      const double guard = speed2 + kCurvatureRestSpeed * kCurvatureRestSpeed;
      ch[kCurvatureSlot] = norm(cross(vel, acc)) / (guard * std::sqrt(guard));
      ch[kKineticSlot] = speed2;
      if (p == static_cast<int>(FeaturePoint::kReach)) reach_velocity = vel;
    }

    const double* pts = points + i * kStride;
    const V3 distal{pts[6], pts[7], pts[8]};
    const V3 head{pts[9], pts[10], pts[11]};
    const V3 pelvis{pts[12], pts[13], pts[14]};
    const V3 reach{pts[21], pts[22], pts[23]};
    const double reach2 = std::max(dot(reach, reach), 1e-12);
    double* limb = out + limb_channel(0);
    limb[0] = angle[static_cast<std::size_t>(i)];
    limb[1] = first_derivative(angle_at, i);
    limb[2] = second_derivative(angle_at, i);
    limb[3] = first_derivative(extension_at, i);
    limb[4] = norm(cross(reach, reach_velocity)) / reach2;
    limb[5] = std::atan2(reach.y, std::sqrt(reach.x * reach.x + reach.z * reach.z));
    limb[6] = norm(distal - head);
    limb[7] = norm(distal - pelvis);
  }
}

}  // namespace labanseg::feature_bank_detail
