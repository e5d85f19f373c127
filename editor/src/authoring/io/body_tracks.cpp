#include "labanseg/authoring/io/body_tracks.h"

#include <cmath>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/runtime/pose_resampler.h"

namespace labanseg {

int BodyTracks::native_frame(int f) const {
  const int n = static_cast<int>(std::lround(f / fps * native_fps));
  return n < 0 ? 0 : (n >= native_frame_count ? native_frame_count - 1 : n);
}

RolePose role_pose_at(const Take& take, const WorldTracks& world, const RoleMap& roles, int frame,
                      bool* present) {
  RolePose pose;
  bool all_present = true;
  for (int r = 0; r < kRoleCount; ++r) {
    const int n = roles.count[r];
    if (n == 0) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      const int j = roles.joint[r][k];
      sum += world.position_at(frame, j);
      all_present = all_present && take.is_present(frame, j);
    }
    sum /= n;
    pose.p[r] = Vec3f{static_cast<float>(sum.x()), static_cast<float>(sum.y()),
                      static_cast<float>(sum.z())};
  }
  if (present != nullptr) *present = all_present;
  return pose;
}

BodyTracks make_body_tracks(const Take& take, const RoleMap& roles, FacingSource facing) {
  require_roles(take, roles);
  const WorldTracks world = forward_kinematics(take);
  BodyTracks tracks;
  tracks.native_fps = take.fps;
  tracks.native_frame_count = take.frame_count;
  tracks.legs_mapped = roles.has_legs();
  const int out_frames = resampled_frame_count(take.frame_count, take.fps);
  tracks.world.reserve(static_cast<std::size_t>(out_frames));
  tracks.valid.reserve(static_cast<std::size_t>(out_frames));

  PoseResampler resampler;
  std::vector<RolePose> ticks(static_cast<std::size_t>(resampler.max_outputs_per_push(1.0 / take.fps)));
  bool previous_present = true;
  for (int f = 0; f < take.frame_count; ++f) {
    bool present = true;
    const RolePose pose = role_pose_at(take, world, roles, f, &present);
    const int n = resampler.push(f / take.fps, pose, Span<RolePose>(ticks));
    for (int k = 0; k < n; ++k) {
      tracks.world.push_back(ticks[static_cast<std::size_t>(k)]);
      tracks.valid.push_back(present && previous_present ? 1 : 0);
    }
    previous_present = present;
  }

  std::vector<float> scratch(tracks.world.size());
  tracks.body_scale_m = take_body_scale(Span<const RolePose>(tracks.world), Span<float>(scratch));
  if (!(tracks.body_scale_m > 0.f)) {
    throw InputError::in_file(take.source, "cannot estimate a body scale: the arm and shoulder "
                                           "joints coincide or are not finite on every frame");
  }
  tracks.body.resize(tracks.world.size());
  float angle = 0.f;
  for (std::size_t f = 0; f < tracks.world.size(); ++f) {
    angle = facing_angle(tracks.world[f], tracks.legs_mapped, facing, angle);
    to_body_frame(tracks.world[f], angle, tracks.body_scale_m, tracks.body[f]);
  }
  return tracks;
}

std::vector<LimbFrame> limb_track_of(const BodyTracks& tracks, Limb limb) {
  std::vector<LimbFrame> track(tracks.body.size());
  limb_track(Span<const RolePose>(tracks.body), limb, Span<LimbFrame>(track));
  return track;
}

}  // namespace labanseg
