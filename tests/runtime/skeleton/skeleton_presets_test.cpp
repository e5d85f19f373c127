// Joint-role presets for live skeletons: each source's documented joints feed the roles (the
// gleno-humeral joint, not the clavicle; the ankle, not the toes; MediaPipe's torso from means),
// spelled as each API spells them; detect_roles() recognises the sources and leaves every other
// skeleton to its naming families.
#include "labanseg/runtime/skeleton_presets.h"

#include <doctest/doctest.h>

#include <string>
#include <string_view>
#include <vector>

using namespace labanseg;

namespace {

using Names = std::vector<std::string_view>;

// The joints feeding `role`, by name, joined with '+'.
std::string role_joints(const Names& names, const RoleMap& roles, JointRole role) {
  std::string out;
  for (int k = 0; k < roles.count[static_cast<int>(role)]; ++k) {
    out += (k ? "+" : "") + std::string(names[static_cast<std::size_t>(roles.joint[static_cast<int>(role)][k])]);
  }
  return out;
}

RoleMap detected(const Names& names) {
  RoleMap roles;
  detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  return roles;
}

Names preset_names(SkeletonPreset p) {
  const Span<const std::string_view> s = skeleton_preset_joint_names(p);
  return Names(s.begin(), s.end());
}

bool detects_as(const Names& names, SkeletonPreset expected) {
  SkeletonPreset found;
  return detect_skeleton_preset(Span<const std::string_view>(names.data(), names.size()), found) && found == expected;
}

}  // namespace

TEST_CASE("index-ordered sources list their joints as their APIs count them") {
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kOpenXrFbBody).size() == 70);  // XR_BODY_JOINT_COUNT_FB
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kAzureKinect).size() == 32);   // K4ABT_JOINT_COUNT
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kMediaPipePose).size() == 33);
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kOpenXrFbBody)[19] == "LEFT_HAND_WRIST");
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kAzureKinect)[20] == "ANKLE_LEFT");
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kMediaPipePose)[16] == "right_wrist");
  CHECK(skeleton_preset_joint_names(SkeletonPreset::kUnrealMannequin).size() == 0);
  for (int i = 0; i < kSkeletonPresetCount; ++i) {
    SkeletonPreset back;
    REQUIRE(skeleton_preset_from_name(skeleton_preset_name(SkeletonPreset(i)), back));
    CHECK(back == SkeletonPreset(i));
  }
}

TEST_CASE("OpenXR FB body: the arm joints, not the shoulder (clavicle); enum spellings accepted") {
  Names names = preset_names(SkeletonPreset::kOpenXrFbBody);
  const RoleMap roles = detected(names);
  CHECK(roles.has_required());
  CHECK_FALSE(roles.has_legs());  // XR_FB_body_tracking is upper body only
  CHECK(role_joints(names, roles, JointRole::kLeftShoulder) == "LEFT_ARM_UPPER");
  CHECK(role_joints(names, roles, JointRole::kRightElbow) == "RIGHT_ARM_LOWER");
  CHECK(role_joints(names, roles, JointRole::kLeftWrist) == "LEFT_HAND_WRIST");
  CHECK(role_joints(names, roles, JointRole::kSternum) == "CHEST");
  CHECK(role_joints(names, roles, JointRole::kPelvis) == "HIPS");
  // The same joints as the C enum names them.
  std::vector<std::string> spelled;
  for (std::string_view n : names) spelled.push_back("XR_BODY_JOINT_" + std::string(n) + "_FB");
  Names enum_names(spelled.begin(), spelled.end());
  CHECK(detects_as(enum_names, SkeletonPreset::kOpenXrFbBody));
  CHECK(role_joints(enum_names, detected(enum_names), JointRole::kLeftShoulder) == "XR_BODY_JOINT_LEFT_ARM_UPPER_FB");
}

TEST_CASE("Azure Kinect: the ankle, not the foot; SPINE_CHEST, not the neck") {
  const Names names = preset_names(SkeletonPreset::kAzureKinect);
  CHECK(detects_as(names, SkeletonPreset::kAzureKinect));
  const RoleMap roles = detected(names);
  CHECK(roles.has_legs());
  CHECK(role_joints(names, roles, JointRole::kLeftAnkle) == "ANKLE_LEFT");
  CHECK(role_joints(names, roles, JointRole::kSternum) == "SPINE_CHEST");
  CHECK(role_joints(names, roles, JointRole::kRightShoulder) == "SHOULDER_RIGHT");
  const Names prefixed = {"K4ABT_JOINT_PELVIS", "K4ABT_JOINT_SPINE_CHEST", "K4ABT_JOINT_HEAD",
                          "K4ABT_JOINT_SHOULDER_LEFT", "K4ABT_JOINT_ELBOW_LEFT", "K4ABT_JOINT_WRIST_LEFT",
                          "K4ABT_JOINT_SHOULDER_RIGHT", "K4ABT_JOINT_ELBOW_RIGHT", "K4ABT_JOINT_WRIST_RIGHT"};
  CHECK(detected(prefixed).has_required());
}

TEST_CASE("ARKit body: left_arm_joint is the shoulder, left_shoulder_1_joint the clavicle") {
  const Names names = {"root", "hips_joint", "left_upLeg_joint", "left_leg_joint", "left_foot_joint",
                       "right_upLeg_joint", "right_leg_joint", "right_foot_joint", "spine_1_joint", "spine_4_joint",
                       "spine_7_joint", "left_shoulder_1_joint", "left_arm_joint", "left_forearm_joint",
                       "left_hand_joint", "right_shoulder_1_joint", "right_arm_joint", "right_forearm_joint",
                       "right_hand_joint", "neck_1_joint", "head_joint"};
  CHECK(detects_as(names, SkeletonPreset::kArKitBody));
  const RoleMap roles = detected(names);
  CHECK(roles.has_required());
  CHECK(roles.has_legs());
  CHECK(role_joints(names, roles, JointRole::kLeftShoulder) == "left_arm_joint");
  CHECK(role_joints(names, roles, JointRole::kLeftElbow) == "left_forearm_joint");
  CHECK(role_joints(names, roles, JointRole::kPelvis) == "hips_joint");
  CHECK(role_joints(names, roles, JointRole::kLeftKnee) == "left_leg_joint");
}

TEST_CASE("MediaPipe Pose: positions only, the torso from means of landmarks") {
  const Names names = preset_names(SkeletonPreset::kMediaPipePose);
  CHECK(detects_as(names, SkeletonPreset::kMediaPipePose));
  const RoleMap roles = detected(names);
  CHECK(roles.has_required());
  CHECK(role_joints(names, roles, JointRole::kPelvis) == "left_hip+right_hip");
  CHECK(role_joints(names, roles, JointRole::kSternum) == "left_shoulder+right_shoulder");
  CHECK(role_joints(names, roles, JointRole::kHead) == "nose");
  CHECK(role_joints(names, roles, JointRole::kRightAnkle) == "right_ankle");
  // Python's PoseLandmark spells them in capitals.
  const Names upper = {"NOSE", "LEFT_SHOULDER", "RIGHT_SHOULDER", "LEFT_ELBOW", "RIGHT_ELBOW", "LEFT_WRIST",
                       "RIGHT_WRIST", "LEFT_HIP", "RIGHT_HIP"};
  CHECK(detects_as(upper, SkeletonPreset::kMediaPipePose));
}

TEST_CASE("Unreal mannequin (UE4 and UE5) and Mixamo: the preset agrees with the naming families") {
  const Names ue4 = {"root", "pelvis", "spine_01", "spine_02", "spine_03", "clavicle_l", "upperarm_l", "lowerarm_l",
                     "hand_l", "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r", "neck_01", "head",
                     "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r", "ball_r"};
  Names ue5 = ue4;
  ue5.insert(ue5.begin() + 5, {"spine_04", "spine_05"});
  const Names mixamo = {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2",
                        "mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftShoulder", "mixamorig:LeftArm",
                        "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightShoulder",
                        "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand",
                        "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:RightUpLeg",
                        "mixamorig:RightLeg", "mixamorig:RightFoot"};
  const Names glued = {"mixamorigHips", "mixamorigSpine2", "mixamorigHead", "mixamorigLeftArm",
                       "mixamorigLeftForeArm", "mixamorigLeftHand", "mixamorigRightArm", "mixamorigRightForeArm",
                       "mixamorigRightHand"};
  const std::pair<const Names*, SkeletonPreset> cases[] = {{&ue4, SkeletonPreset::kUnrealMannequin},
                                                            {&ue5, SkeletonPreset::kUnrealMannequin},
                                                            {&mixamo, SkeletonPreset::kMixamo},
                                                            {&glued, SkeletonPreset::kMixamo}};
  for (const auto& [names, preset] : cases) {
    CAPTURE((*names)[1]);
    CHECK(detects_as(*names, preset));
    RoleMap by_preset;
    apply_skeleton_preset(preset, Span<const std::string_view>(names->data(), names->size()), by_preset);
    const RoleMap by_detection = detected(*names);
    for (int r = 0; r < kRoleCount; ++r) {
      CAPTURE(role_name(JointRole(r)));
      CHECK(role_joints(*names, by_preset, JointRole(r)) == role_joints(*names, by_detection, JointRole(r)));
    }
  }
  CHECK(role_joints(ue5, detected(ue5), JointRole::kSternum) == "spine_05");
  CHECK(role_joints(ue4, detected(ue4), JointRole::kLeftShoulder) == "upperarm_l");
}

TEST_CASE("skeletons of no live source are left to the naming families") {
  const Names cmu = {"root", "lfemur", "ltibia", "lfoot", "rfemur", "rtibia", "rfoot", "thorax", "head",
                     "lhumerus", "lradius", "lwrist", "rhumerus", "rradius", "rwrist"};
  const Names bandai = {"Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L",
                        "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L",
                        "Foot_L", "UpperLeg_R", "LowerLeg_R", "Foot_R"};
  const Names bvh = {"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm",
                     "LeftHand", "RightShoulder", "RightArm", "RightForeArm", "RightHand"};  // Mixamo-like, no prefix
  for (const Names* names : {&cmu, &bandai, &bvh}) {
    SkeletonPreset found;
    CHECK_FALSE(detect_skeleton_preset(Span<const std::string_view>(names->data(), names->size()), found));
    CHECK(detected(*names).has_required());
  }
  // A partial OpenXR list (no wrists) is not taken for the source.
  Names partial = preset_names(SkeletonPreset::kOpenXrFbBody);
  partial.erase(partial.begin() + 19);
  partial.erase(partial.begin() + 44);
  SkeletonPreset found;
  CHECK_FALSE(detect_skeleton_preset(Span<const std::string_view>(partial.data(), partial.size()), found));
}
