// Joint roles: which joints of a skeleton the method reads (DESIGN.md, method step 1).
//
// A role is fed by one joint, or by the mean of up to four (marker sets: the wrist centre is
// the mean of LWRA and LWRB, the pelvis the mean of the four pelvis markers).
#pragma once

#include <cstdint>
#include <string_view>

#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

enum class JointRole : std::uint8_t {
  // Required by every method: torso reference and both arms.
  kSternum,
  kHead,
  kPelvis,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,  // the arm's end effector
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  // Optional: legs, for whole-body limbs.
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,  // the leg's end effector
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kCount
};

constexpr int kRoleCount = static_cast<int>(JointRole::kCount);
constexpr int kRequiredRoleCount = static_cast<int>(JointRole::kLeftHip);
constexpr int kMaxJointsPerRole = 4;

// Lower-case role name as used in role-map files and messages, e.g. "left_wrist".
const char* role_name(JointRole role);
// The role named `name` (as role_name prints it); false when no role has that name.
bool role_from_name(std::string_view name, JointRole& out);
// The role on the other side of the body (left <-> right); torso roles map to themselves.
JointRole mirrored_role(JointRole role);

// Which joints feed each role. joint[r][k] is a joint index, or -1 past `count[r]`.
struct RoleMap {
  std::int32_t joint[kRoleCount][kMaxJointsPerRole];
  std::int32_t count[kRoleCount];

  RoleMap();
  bool has(JointRole role) const { return count[static_cast<int>(role)] > 0; }
  bool has_required() const;
  bool has_legs() const;
  // Sets `role` to be fed by `joints` (1..4 indices); false when the size is out of range.
  bool assign(JointRole role, Span<const std::int32_t> joints);
};

// Detects roles from joint (or marker) names by naming family, not by a list of exact names:
// a name is read as a side and a part after dropping a namespace ("mixamorig:", "Daniel:") and
// one rig prefix ("mixamorig_", "Character1_", "Bip01 ", "DEF-", "J_Bip_"), ignoring case and
// the separators '_', '.', '-', ' '. Sides: "_L"/".L"/"_l" at the end, "L_"/"l_"/"L " at the
// start, "Left"/"Right" at either end, or a glued l/r before a limb part ("lhumerus", "LELB").
// Parts have synonyms (upper arm: humerus/arm/upperarm; forearm: radius/forearm/lowerarm/elbow;
// wrist/hand; thigh: femur/upleg/upperleg/thigh/hip; shin: tibia/leg/lowerleg/shin/calf/knee;
// foot/ankle; the torso's thorax/spine2.../chest/neck/head/hips/pelvis/root) and Plug-in Gait
// markers (STRN, CLAV, LSHO, LELB, LWRA+LWRB, LASI+LPSI, ...) average into a role. The full
// rule and order of preference is at the top of joint_roles.cpp. Examples: CMU ASF lhumerus,
// BVH LeftArm, Bandai UpperArm_L, Unreal upperarm_l, rigify upper_arm.L, HumanIK
// Character1_LeftArm, Biped "Bip01 L UpperArm" all feed left_shoulder.
// Before the families, a skeleton of a live source (OpenXR FB body, Azure Kinect, ARKit,
// MediaPipe Pose, the Unreal mannequin, Mixamo: skeleton_presets.h) is recognised by its joint
// names and mapped by its preset.
// Roles already present in `inout` are kept (an explicit map wins). Missing roles stay
// unmapped. Returns kOk when every required role is mapped afterwards, else kMissingRole
// (the roles found are written either way). Allocates nothing.
Status detect_roles(Span<const std::string_view> joint_names, RoleMap& inout);

}  // namespace labanseg
