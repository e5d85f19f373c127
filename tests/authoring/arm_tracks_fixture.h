// Hand-built BodyTracks for the segmentation tests: a body-frame skeleton whose right wrist
// and elbow follow a scripted path (the left arm mirrors it, so both arms agree and the merge
// leaves one segment per motion). Units: body units, 30 Hz frames.
#pragma once

#include <functional>

#include "labanseg/authoring/io/body_tracks.h"

namespace labanseg::test {

// `wrist(t)` gives the right wrist in the body frame at time t (seconds); the elbow sits
// halfway between the shoulder and the wrist, lifted by 0.1.
inline BodyTracks make_arm_tracks(int frames, const std::function<Vec3f(double)>& wrist) {
  BodyTracks tracks;
  tracks.fps = 30.0;
  tracks.native_fps = 30.0;
  tracks.native_frame_count = frames;
  tracks.body_scale_m = 1.f;
  const Vec3f right_shoulder{-0.5f, 0.f, 0.f};
  for (int f = 0; f < frames; ++f) {
    RolePose p;
    p[JointRole::kSternum] = {0.f, 0.f, 0.f};
    p[JointRole::kHead] = {0.f, 0.6f, 0.f};
    p[JointRole::kPelvis] = {0.f, -1.5f, 0.f};
    const Vec3f w = wrist(f / 30.0);
    const Vec3f e = (right_shoulder + w) * 0.5f + Vec3f{0.f, 0.1f, 0.f};
    p[JointRole::kRightShoulder] = right_shoulder;
    p[JointRole::kRightElbow] = e;
    p[JointRole::kRightWrist] = w;
    p[JointRole::kLeftShoulder] = {-right_shoulder.x, right_shoulder.y, right_shoulder.z};
    p[JointRole::kLeftElbow] = {-e.x, e.y, e.z};
    p[JointRole::kLeftWrist] = {-w.x, w.y, w.z};
    tracks.body.push_back(p);
  }
  tracks.world = tracks.body;
  tracks.valid.assign(static_cast<std::size_t>(frames), 1);
  return tracks;
}

// Minimum-jerk progress 10u^3 - 15u^4 + 6u^5 for u in [0, 1] (clamped): speed zero at both ends.
inline double min_jerk(double u) {
  u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

}  // namespace labanseg::test
