#include "labanseg/runtime/body_frame.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "labanseg/runtime/limb.h"

using namespace labanseg;

namespace {

// A T-posed figure facing +Z at `origin`, turned by `yaw` radians about +Y, scaled by `s`.
RolePose t_pose(Vec3f origin, float yaw, float s) {
  RolePose local;
  local[JointRole::kSternum] = {0.f, 1.4f, 0.f};
  local[JointRole::kHead] = {0.f, 1.65f, 0.f};
  local[JointRole::kPelvis] = {0.f, 1.0f, 0.f};
  local[JointRole::kLeftShoulder] = {0.2f, 1.45f, 0.f};
  local[JointRole::kLeftElbow] = {0.5f, 1.45f, 0.f};
  local[JointRole::kLeftWrist] = {0.75f, 1.45f, 0.1f};
  local[JointRole::kRightShoulder] = {-0.2f, 1.45f, 0.f};
  local[JointRole::kRightElbow] = {-0.5f, 1.45f, 0.f};
  local[JointRole::kRightWrist] = {-0.75f, 1.45f, 0.3f};
  local[JointRole::kLeftHip] = {0.1f, 1.0f, 0.f};
  local[JointRole::kRightHip] = {-0.1f, 1.0f, 0.f};
  RolePose world;
  const float c = std::cos(yaw), sn = std::sin(yaw);
  for (int r = 0; r < kRoleCount; ++r) {
    const Vec3f p = local.p[r] * s;
    // Rotation about +Y by +yaw.
    world.p[r] = Vec3f{c * p.x - sn * p.z, p.y, sn * p.x + c * p.z} + origin;
  }
  return world;
}

void check_near(Vec3f a, Vec3f b, float eps = 1e-5f) {
  CHECK(a.x == doctest::Approx(b.x).epsilon(eps));
  CHECK(a.y == doctest::Approx(b.y).epsilon(eps));
  CHECK(a.z == doctest::Approx(b.z).epsilon(eps));
}

}  // namespace

TEST_CASE("body scale is the mean of upper arms, forearms and shoulder width") {
  const RolePose pose = t_pose({}, 0.f, 1.f);
  // Upper arms 0.3, forearms sqrt(0.25^2 + 0.1^2) and sqrt(0.25^2 + 0.3^2), shoulders 0.4.
  const float expected = (0.3f + std::sqrt(0.0725f) + 0.3f + std::sqrt(0.1525f) + 0.4f) / 5.f;
  CHECK(pose_body_scale(pose) == doctest::Approx(expected));
  RolePose broken = pose;
  broken[JointRole::kLeftElbow].x = NAN;
  CHECK(pose_body_scale(broken) == 0.f);
}

TEST_CASE("the body frame removes position, heading and size") {
  const RolePose reference = t_pose({}, 0.f, 1.f);
  const float ref_scale = pose_body_scale(reference);
  RolePose ref_body;
  to_body_frame(reference, facing_angle(reference, true, FacingSource::kHipsIfMapped, 0.f), ref_scale, ref_body);

  for (float yaw : {0.3f, -2.0f, 3.0f}) {
    const RolePose moved = t_pose({3.f, 0.1f, -7.f}, yaw, 1.3f);
    const float scale = pose_body_scale(moved);
    CHECK(scale == doctest::Approx(1.3f * ref_scale));
    RolePose body;
    to_body_frame(moved, facing_angle(moved, true, FacingSource::kHipsIfMapped, 0.f), scale, body);
    for (int r = 0; r < kRoleCount; ++r) check_near(body.p[r], ref_body.p[r], 1e-4f);
  }
  // Sternum at the origin, left shoulder on +X.
  check_near(ref_body[JointRole::kSternum], {0.f, 0.f, 0.f});
  CHECK(ref_body[JointRole::kLeftShoulder].x > 0.f);
  CHECK(std::abs(ref_body[JointRole::kLeftShoulder].z) < 1e-6f);
}

TEST_CASE("facing falls back when the lateral line is vertical") {
  RolePose pose = t_pose({}, 0.f, 1.f);
  pose[JointRole::kLeftShoulder] = pose[JointRole::kRightShoulder] + Vec3f{0.f, 0.3f, 0.f};
  CHECK(facing_angle(pose, false, FacingSource::kShoulders, 0.42f) == 0.42f);
}

TEST_CASE("mirroring swaps sides and negates x; twice is the identity") {
  const RolePose pose = t_pose({}, 0.f, 1.f);
  RolePose m, mm;
  mirror_pose(pose, m);
  check_near(m[JointRole::kLeftWrist], {0.75f, 1.45f, 0.3f});  // the right wrist, mirrored
  check_near(m[JointRole::kRightWrist], {-0.75f, 1.45f, 0.1f});
  mirror_pose(m, mm);
  for (int r = 0; r < kRoleCount; ++r) check_near(mm.p[r], pose.p[r]);
  // The left arm presented as a right arm is the mirrored left arm.
  const LimbFrame left = limb_frame(pose, Limb::kLeftArm);
  check_near(left.distal, {-0.75f, 1.45f, 0.1f});
}

TEST_CASE("take body scale is a median, robust to outlier frames") {
  std::vector<RolePose> poses(9, t_pose({}, 0.f, 1.f));
  poses[2] = t_pose({}, 0.f, 5.f);  // one mislabelled frame
  poses[5][JointRole::kRightElbow].y = NAN;
  std::vector<float> scratch(poses.size());
  CHECK(take_body_scale(Span<const RolePose>(poses), Span<float>(scratch)) ==
        doctest::Approx(pose_body_scale(poses[0])));
}
