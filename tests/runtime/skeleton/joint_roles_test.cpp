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

// ---------------------------------------------------------------------------------------------
// Naming families: each skeleton's exact joint per role
// ---------------------------------------------------------------------------------------------

namespace {

// Expected joint name per role, in JointRole order (kRoleCount entries; "" = unmapped).
void check_family(const std::vector<std::string_view>& names,
                  const std::vector<std::string_view>& want) {
  REQUIRE(want.size() == std::size_t(kRoleCount));
  RoleMap roles;
  const Status status =
      detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  for (int r = 0; r < kRoleCount; ++r) {
    INFO("role " << role_name(JointRole(r)));
    if (want[std::size_t(r)].empty()) {
      CHECK(roles.count[r] == 0);
      continue;
    }
    REQUIRE(roles.count[r] == 1);
    CHECK(names[std::size_t(roles.joint[r][0])] == want[std::size_t(r)]);
  }
  CHECK((status == Status::kOk) == roles.has_required());
}

}  // namespace

TEST_CASE("family: Bandai-Namco (UpperArm_L, LowerArm_L, UpperLeg_L, ...)") {
  check_family({"joint_Root", "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L",
                "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",
                "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L", "UpperLeg_R", "LowerLeg_R",
                "Foot_R", "Toes_R"},
               {"Chest", "Head", "Hips", "UpperArm_L", "LowerArm_L", "Hand_L", "UpperArm_R",
                "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L", "Foot_L", "UpperLeg_R",
                "LowerLeg_R", "Foot_R"});
}

TEST_CASE("family: Mixamo with a colon namespace, legs included") {
  check_family({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2",
                "mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftShoulder", "mixamorig:LeftArm",
                "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:LeftHandIndex1",
                "mixamorig:RightShoulder", "mixamorig:RightArm", "mixamorig:RightForeArm",
                "mixamorig:RightHand", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg",
                "mixamorig:LeftFoot", "mixamorig:LeftToeBase", "mixamorig:RightUpLeg",
                "mixamorig:RightLeg", "mixamorig:RightFoot"},
               {"mixamorig:Spine2", "mixamorig:Head", "mixamorig:Hips", "mixamorig:LeftArm",
                "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightArm",
                "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:LeftUpLeg",
                "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:RightUpLeg",
                "mixamorig:RightLeg", "mixamorig:RightFoot"});
}

TEST_CASE("family: Unreal mannequin (upperarm_l, calf_l, spine_03, twist and IK bones ignored)") {
  check_family({"root", "pelvis", "spine_01", "spine_02", "spine_03", "clavicle_l", "upperarm_l",
                "upperarm_twist_01_l", "lowerarm_l", "lowerarm_twist_01_l", "hand_l",
                "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r", "neck_01", "head", "thigh_l",
                "thigh_twist_01_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r",
                "ik_foot_root", "ik_foot_l", "ik_hand_l"},
               {"spine_03", "head", "pelvis", "upperarm_l", "lowerarm_l", "hand_l", "upperarm_r",
                "lowerarm_r", "hand_r", "thigh_l", "calf_l", "foot_l", "thigh_r", "calf_r",
                "foot_r"});
}

TEST_CASE("family: Blender rigify-ish (upper_arm.L, forearm.L, shin.L, DEF- prefix)") {
  check_family({"DEF-spine", "DEF-spine.001", "DEF-spine.002", "DEF-spine.003", "DEF-spine.006",
                "DEF-shoulder.L", "DEF-upper_arm.L", "DEF-upper_arm.L.001", "DEF-forearm.L",
                "DEF-hand.L", "upper_arm.R", "forearm.R", "hand.R", "DEF-thigh.L", "DEF-shin.L",
                "DEF-foot.L", "thigh.R", "shin.R", "foot.R"},
               // rigify's torso ("spine.00N") is not a family: its spine.001 is the best guess
               // for the sternum, and head and pelvis need --roles.
               {"DEF-spine.001", "", "", "DEF-upper_arm.L", "DEF-forearm.L", "DEF-hand.L",
                "upper_arm.R", "forearm.R", "hand.R", "DEF-thigh.L", "DEF-shin.L", "DEF-foot.L",
                "thigh.R", "shin.R", "foot.R"});
}

TEST_CASE("family: HumanIK Character1_ prefix") {
  check_family({"Character1_Reference", "Character1_Hips", "Character1_Spine", "Character1_Spine1",
                "Character1_Spine2", "Character1_Neck", "Character1_Head",
                "Character1_LeftShoulder", "Character1_LeftArm", "Character1_LeftForeArm",
                "Character1_LeftHand", "Character1_RightShoulder", "Character1_RightArm",
                "Character1_RightForeArm", "Character1_RightHand", "Character1_LeftUpLeg",
                "Character1_LeftLeg", "Character1_LeftFoot", "Character1_RightUpLeg",
                "Character1_RightLeg", "Character1_RightFoot"},
               {"Character1_Spine2", "Character1_Head", "Character1_Hips", "Character1_LeftArm",
                "Character1_LeftForeArm", "Character1_LeftHand", "Character1_RightArm",
                "Character1_RightForeArm", "Character1_RightHand", "Character1_LeftUpLeg",
                "Character1_LeftLeg", "Character1_LeftFoot", "Character1_RightUpLeg",
                "Character1_RightLeg", "Character1_RightFoot"});
}

TEST_CASE("family: 3ds Max Biped (Bip01 L UpperArm, Bip01 L Calf)") {
  check_family({"Bip01", "Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine1", "Bip01 Spine2",
                "Bip01 Neck", "Bip01 Head", "Bip01 L Clavicle", "Bip01 L UpperArm",
                "Bip01 L Forearm", "Bip01 L Hand", "Bip01 R Clavicle", "Bip01 R UpperArm",
                "Bip01 R Forearm", "Bip01 R Hand", "Bip01 L Thigh", "Bip01 L Calf",
                "Bip01 L Foot", "Bip01 R Thigh", "Bip01 R Calf", "Bip01 R Foot"},
               {"Bip01 Spine2", "Bip01 Head", "Bip01 Pelvis", "Bip01 L UpperArm",
                "Bip01 L Forearm", "Bip01 L Hand", "Bip01 R UpperArm", "Bip01 R Forearm",
                "Bip01 R Hand", "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot",
                "Bip01 R Thigh", "Bip01 R Calf", "Bip01 R Foot"});
}

TEST_CASE("family: VRM (J_Bip_L_UpperArm, J_Bip_C_Chest) and L_/l_ prefixes, Left/Right suffixes") {
  check_family({"J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_C_UpperChest",
                "J_Bip_C_Neck", "J_Bip_C_Head", "J_Bip_L_Shoulder", "J_Bip_L_UpperArm",
                "J_Bip_L_LowerArm", "J_Bip_L_Hand", "J_Bip_R_UpperArm", "J_Bip_R_LowerArm",
                "J_Bip_R_Hand", "l_thigh", "l_knee", "l_ankle", "ThighRight", "ShinRight",
                "FootRight"},
               {"J_Bip_C_UpperChest", "J_Bip_C_Head", "J_Bip_C_Hips", "J_Bip_L_UpperArm",
                "J_Bip_L_LowerArm", "J_Bip_L_Hand", "J_Bip_R_UpperArm", "J_Bip_R_LowerArm",
                "J_Bip_R_Hand", "l_thigh", "l_knee", "l_ankle", "ThighRight", "ShinRight",
                "FootRight"});
}

TEST_CASE("family: names that only look sided stay unsided") {
  // "lowerarm" and "leg" start with l but are no side; "hip" alone is the pelvis; a lone
  // "Left" is no joint.
  RoleMap roles;
  const std::vector<std::string_view> names = {"lowerarm", "leg", "hip", "Left", "rib"};
  CHECK(detect_roles(Span<const std::string_view>(names.data(), names.size()), roles) ==
        Status::kMissingRole);
  CHECK(roles.count[int(JointRole::kPelvis)] == 1);
  CHECK(roles.joint[int(JointRole::kPelvis)][0] == 2);
  for (int r = 0; r < kRoleCount; ++r) {
    if (r != int(JointRole::kPelvis)) CHECK(roles.count[r] == 0);
  }
}
