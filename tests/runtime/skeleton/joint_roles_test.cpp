#include "labanseg/runtime/joint_roles.h"

#include <doctest/doctest.h>

#include <string_view>
#include <vector>

using namespace labanseg;

namespace {
RoleMap detect(const std::vector<std::string_view>& names) {
  RoleMap roles;
  detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  return roles;
}
}  // namespace

TEST_CASE("roles are found for CMU ASF bone names") {
  const std::vector<std::string_view> names = {"root", "lhipjoint", "lfemur", "ltibia", "lfoot",
      "rhipjoint", "rfemur", "rtibia", "rfoot", "lowerback", "upperback", "thorax", "lowerneck",
      "upperneck", "head", "lclavicle", "lhumerus", "lradius", "lwrist", "lhand", "rclavicle",
      "rhumerus", "rradius", "rwrist", "rhand"};
  const RoleMap roles = detect(names);
  CHECK(roles.has_required());
  CHECK(roles.has_legs());
  CHECK(names[roles.joint[int(JointRole::kSternum)][0]] == "thorax");
  CHECK(names[roles.joint[int(JointRole::kLeftShoulder)][0]] == "lhumerus");
  CHECK(names[roles.joint[int(JointRole::kRightElbow)][0]] == "rradius");
  CHECK(names[roles.joint[int(JointRole::kLeftWrist)][0]] == "lwrist");
  CHECK(names[roles.joint[int(JointRole::kPelvis)][0]] == "root");
  CHECK(names[roles.joint[int(JointRole::kLeftKnee)][0]] == "ltibia");
}

TEST_CASE("BVH names: LeftArm is the shoulder, not the LeftShoulder clavicle; mixamo prefixes") {
  const std::vector<std::string_view> names = {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1",
      "mixamorig:Spine2", "mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftShoulder",
      "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig_RightShoulder",
      "mixamorig_RightArm", "mixamorig_RightForeArm", "mixamorig_RightHand"};
  const RoleMap roles = detect(names);
  CHECK(roles.has_required());
  CHECK_FALSE(roles.has_legs());
  CHECK(names[roles.joint[int(JointRole::kLeftShoulder)][0]] == "mixamorig:LeftArm");
  CHECK(names[roles.joint[int(JointRole::kRightShoulder)][0]] == "mixamorig_RightArm");
  CHECK(names[roles.joint[int(JointRole::kSternum)][0]] == "mixamorig:Spine2");
  CHECK(names[roles.joint[int(JointRole::kRightWrist)][0]] == "mixamorig_RightHand");
}

TEST_CASE("Plug-in Gait markers: wrist bar and waist markers are averaged") {
  const std::vector<std::string_view> names = {"Daniel:LFHD", "Daniel:RFHD", "Daniel:LBHD",
      "Daniel:RBHD", "Daniel:CLAV", "Daniel:STRN", "Daniel:LSHO", "Daniel:LELB", "Daniel:LWRA",
      "Daniel:LWRB", "Daniel:RSHO", "Daniel:RELB", "Daniel:RWRA", "Daniel:RWRB", "Daniel:LFWT",
      "Daniel:RFWT", "Daniel:LBWT", "Daniel:RBWT", "Daniel:LKNE", "Daniel:LANK", "Daniel:RKNE",
      "Daniel:RANK"};
  const RoleMap roles = detect(names);
  CHECK(roles.has_required());
  CHECK(roles.has_legs());
  CHECK(roles.count[int(JointRole::kLeftWrist)] == 2);
  CHECK(roles.count[int(JointRole::kPelvis)] == 4);
  CHECK(roles.count[int(JointRole::kHead)] == 4);
  CHECK(names[roles.joint[int(JointRole::kSternum)][0]] == "Daniel:STRN");
}

TEST_CASE("an explicit role survives detection; missing roles stay unmapped") {
  const std::vector<std::string_view> names = {"a", "b", "LeftHand"};
  RoleMap roles;
  const std::int32_t joints[] = {0};
  REQUIRE(roles.assign(JointRole::kLeftWrist, joints));
  detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  CHECK(roles.joint[int(JointRole::kLeftWrist)][0] == 0);
  CHECK_FALSE(roles.has(JointRole::kSternum));
  CHECK_FALSE(roles.has_required());
}

TEST_CASE("role names round trip and mirror") {
  for (int r = 0; r < kRoleCount; ++r) {
    JointRole back;
    REQUIRE(role_from_name(role_name(JointRole(r)), back));
    CHECK(int(back) == r);
    CHECK(mirrored_role(mirrored_role(JointRole(r))) == JointRole(r));
  }
  CHECK(mirrored_role(JointRole::kLeftWrist) == JointRole::kRightWrist);
  JointRole unused;
  CHECK_FALSE(role_from_name("elbow", unused));
}
