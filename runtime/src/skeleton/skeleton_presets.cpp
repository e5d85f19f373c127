#include "labanseg/runtime/skeleton_presets.h"

#include <cctype>

namespace labanseg {
namespace {

using JR = JointRole;

// How one role is fed in a preset: alternatives separated by '|', best first; each alternative
// is one joint or the mean of joints joined by '+' (at most kMaxJointsPerRole).
struct RoleRule {
  JointRole role;
  const char* joints;
};

struct Preset {
  const char* name;
  // Decorations a source puts around its documented names (matched ignoring case): an
  // enum's prefix and suffix, a rig's glued prefix. Empty: none.
  const char* prefix;
  const char* suffix;
  // A text one of the joint names must contain (ignoring case) for detect_skeleton_preset()
  // to pick the preset; null: the rules alone decide.
  const char* signature;
  const RoleRule* rules;  // ends with a null `joints`
  Span<const std::string_view> joints_in_order;
};

// [SECTION] OpenXR XR_FB_body_tracking: XrBodyJointFB, 70 joints (OpenXR 1.0 registry). Its
// LEFT_SHOULDER is the clavicle; the gleno-humeral joint is where LEFT_ARM_UPPER starts.
constexpr std::string_view kOpenXrFbJoints[] = {
    "ROOT", "HIPS", "SPINE_LOWER", "SPINE_MIDDLE", "SPINE_UPPER", "CHEST", "NECK", "HEAD",
    "LEFT_SHOULDER", "LEFT_SCAPULA", "LEFT_ARM_UPPER", "LEFT_ARM_LOWER", "LEFT_HAND_WRIST_TWIST",
    "RIGHT_SHOULDER", "RIGHT_SCAPULA", "RIGHT_ARM_UPPER", "RIGHT_ARM_LOWER", "RIGHT_HAND_WRIST_TWIST",
    "LEFT_HAND_PALM", "LEFT_HAND_WRIST", "LEFT_HAND_THUMB_METACARPAL", "LEFT_HAND_THUMB_PROXIMAL",
    "LEFT_HAND_THUMB_DISTAL", "LEFT_HAND_THUMB_TIP", "LEFT_HAND_INDEX_METACARPAL", "LEFT_HAND_INDEX_PROXIMAL",
    "LEFT_HAND_INDEX_INTERMEDIATE", "LEFT_HAND_INDEX_DISTAL", "LEFT_HAND_INDEX_TIP",
    "LEFT_HAND_MIDDLE_METACARPAL", "LEFT_HAND_MIDDLE_PROXIMAL", "LEFT_HAND_MIDDLE_INTERMEDIATE",
    "LEFT_HAND_MIDDLE_DISTAL", "LEFT_HAND_MIDDLE_TIP", "LEFT_HAND_RING_METACARPAL", "LEFT_HAND_RING_PROXIMAL",
    "LEFT_HAND_RING_INTERMEDIATE", "LEFT_HAND_RING_DISTAL", "LEFT_HAND_RING_TIP", "LEFT_HAND_LITTLE_METACARPAL",
    "LEFT_HAND_LITTLE_PROXIMAL", "LEFT_HAND_LITTLE_INTERMEDIATE", "LEFT_HAND_LITTLE_DISTAL", "LEFT_HAND_LITTLE_TIP",
    "RIGHT_HAND_PALM", "RIGHT_HAND_WRIST", "RIGHT_HAND_THUMB_METACARPAL", "RIGHT_HAND_THUMB_PROXIMAL",
    "RIGHT_HAND_THUMB_DISTAL", "RIGHT_HAND_THUMB_TIP", "RIGHT_HAND_INDEX_METACARPAL", "RIGHT_HAND_INDEX_PROXIMAL",
    "RIGHT_HAND_INDEX_INTERMEDIATE", "RIGHT_HAND_INDEX_DISTAL", "RIGHT_HAND_INDEX_TIP",
    "RIGHT_HAND_MIDDLE_METACARPAL", "RIGHT_HAND_MIDDLE_PROXIMAL", "RIGHT_HAND_MIDDLE_INTERMEDIATE",
    "RIGHT_HAND_MIDDLE_DISTAL", "RIGHT_HAND_MIDDLE_TIP", "RIGHT_HAND_RING_METACARPAL", "RIGHT_HAND_RING_PROXIMAL",
    "RIGHT_HAND_RING_INTERMEDIATE", "RIGHT_HAND_RING_DISTAL", "RIGHT_HAND_RING_TIP", "RIGHT_HAND_LITTLE_METACARPAL",
    "RIGHT_HAND_LITTLE_PROXIMAL", "RIGHT_HAND_LITTLE_INTERMEDIATE", "RIGHT_HAND_LITTLE_DISTAL",
    "RIGHT_HAND_LITTLE_TIP"};
constexpr RoleRule kOpenXrFbRules[] = {
    {JR::kPelvis, "HIPS"},
    {JR::kSternum, "CHEST"},
    {JR::kHead, "HEAD"},
    {JR::kLeftShoulder, "LEFT_ARM_UPPER"},
    {JR::kLeftElbow, "LEFT_ARM_LOWER"},
    {JR::kLeftWrist, "LEFT_HAND_WRIST"},
    {JR::kRightShoulder, "RIGHT_ARM_UPPER"},
    {JR::kRightElbow, "RIGHT_ARM_LOWER"},
    {JR::kRightWrist, "RIGHT_HAND_WRIST"},
    {JR::kCount, nullptr}};

// [SECTION] Azure Kinect Body Tracking: k4abt_joint_id_t, 32 joints (SDK 1.1). CLAVICLE_* is
// the clavicle, SHOULDER_* the gleno-humeral joint; FOOT_* is the toes, ANKLE_* the ankle.
constexpr std::string_view kAzureKinectJoints[] = {
    "PELVIS", "SPINE_NAVEL", "SPINE_CHEST", "NECK", "CLAVICLE_LEFT", "SHOULDER_LEFT", "ELBOW_LEFT",
    "WRIST_LEFT", "HAND_LEFT", "HANDTIP_LEFT", "THUMB_LEFT", "CLAVICLE_RIGHT", "SHOULDER_RIGHT",
    "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT", "HIP_LEFT", "KNEE_LEFT",
    "ANKLE_LEFT", "FOOT_LEFT", "HIP_RIGHT", "KNEE_RIGHT", "ANKLE_RIGHT", "FOOT_RIGHT", "HEAD", "NOSE",
    "EYE_LEFT", "EAR_LEFT", "EYE_RIGHT", "EAR_RIGHT"};
constexpr RoleRule kAzureKinectRules[] = {
    {JR::kPelvis, "PELVIS"},         {JR::kSternum, "SPINE_CHEST"},     {JR::kHead, "HEAD"},
    {JR::kLeftShoulder, "SHOULDER_LEFT"}, {JR::kLeftElbow, "ELBOW_LEFT"}, {JR::kLeftWrist, "WRIST_LEFT"},
    {JR::kRightShoulder, "SHOULDER_RIGHT"}, {JR::kRightElbow, "ELBOW_RIGHT"}, {JR::kRightWrist, "WRIST_RIGHT"},
    {JR::kLeftHip, "HIP_LEFT"},      {JR::kLeftKnee, "KNEE_LEFT"},      {JR::kLeftAnkle, "ANKLE_LEFT"},
    {JR::kRightHip, "HIP_RIGHT"},    {JR::kRightKnee, "KNEE_RIGHT"},    {JR::kRightAnkle, "ANKLE_RIGHT"},
    {JR::kCount, nullptr}};

// [SECTION] ARKit ARSkeleton3D: left_shoulder_1_joint is the clavicle; left_arm_joint the
// upper arm (from the shoulder), left_forearm_joint from the elbow; spine_7_joint the top of
// the spine's seven.
constexpr RoleRule kArKitRules[] = {
    {JR::kPelvis, "hips_joint"},          {JR::kSternum, "spine_7_joint"},      {JR::kHead, "head_joint"},
    {JR::kLeftShoulder, "left_arm_joint"}, {JR::kLeftElbow, "left_forearm_joint"}, {JR::kLeftWrist, "left_hand_joint"},
    {JR::kRightShoulder, "right_arm_joint"}, {JR::kRightElbow, "right_forearm_joint"},
    {JR::kRightWrist, "right_hand_joint"}, {JR::kLeftHip, "left_upLeg_joint"}, {JR::kLeftKnee, "left_leg_joint"},
    {JR::kLeftAnkle, "left_foot_joint"},  {JR::kRightHip, "right_upLeg_joint"}, {JR::kRightKnee, "right_leg_joint"},
    {JR::kRightAnkle, "right_foot_joint"}, {JR::kCount, nullptr}};

// [SECTION] MediaPipe Pose: 33 landmarks, in index order (PoseLandmark). No torso joints: the
// pelvis and sternum are means of the hips and shoulders, the head is the nose.
constexpr std::string_view kMediaPipeJoints[] = {
    "nose", "left_eye_inner", "left_eye", "left_eye_outer", "right_eye_inner", "right_eye", "right_eye_outer",
    "left_ear", "right_ear", "mouth_left", "mouth_right", "left_shoulder", "right_shoulder", "left_elbow",
    "right_elbow", "left_wrist", "right_wrist", "left_pinky", "right_pinky", "left_index", "right_index",
    "left_thumb", "right_thumb", "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle",
    "right_ankle", "left_heel", "right_heel", "left_foot_index", "right_foot_index"};
constexpr RoleRule kMediaPipeRules[] = {
    {JR::kPelvis, "left_hip+right_hip"}, {JR::kSternum, "left_shoulder+right_shoulder"}, {JR::kHead, "nose"},
    {JR::kLeftShoulder, "left_shoulder"}, {JR::kLeftElbow, "left_elbow"},  {JR::kLeftWrist, "left_wrist"},
    {JR::kRightShoulder, "right_shoulder"}, {JR::kRightElbow, "right_elbow"}, {JR::kRightWrist, "right_wrist"},
    {JR::kLeftHip, "left_hip"},          {JR::kLeftKnee, "left_knee"},    {JR::kLeftAnkle, "left_ankle"},
    {JR::kRightHip, "right_hip"},        {JR::kRightKnee, "right_knee"},  {JR::kRightAnkle, "right_ankle"},
    {JR::kCount, nullptr}};

// [SECTION] Unreal mannequin (UE4: spine_01..03; UE5: spine_01..05). clavicle_l is the clavicle.
constexpr RoleRule kUnrealRules[] = {
    {JR::kPelvis, "pelvis"},        {JR::kSternum, "spine_05|spine_03"}, {JR::kHead, "head"},
    {JR::kLeftShoulder, "upperarm_l"}, {JR::kLeftElbow, "lowerarm_l"},  {JR::kLeftWrist, "hand_l"},
    {JR::kRightShoulder, "upperarm_r"}, {JR::kRightElbow, "lowerarm_r"}, {JR::kRightWrist, "hand_r"},
    {JR::kLeftHip, "thigh_l"},      {JR::kLeftKnee, "calf_l"},         {JR::kLeftAnkle, "foot_l"},
    {JR::kRightHip, "thigh_r"},     {JR::kRightKnee, "calf_r"},        {JR::kRightAnkle, "foot_r"},
    {JR::kCount, nullptr}};

// [SECTION] Mixamo: "mixamorig:" (or "mixamorig1:", or glued "mixamorigLeftArm"). LeftShoulder
// is the clavicle; LeftArm starts at the shoulder.
constexpr RoleRule kMixamoRules[] = {
    {JR::kPelvis, "Hips"},          {JR::kSternum, "Spine2"},           {JR::kHead, "Head"},
    {JR::kLeftShoulder, "LeftArm"}, {JR::kLeftElbow, "LeftForeArm"},   {JR::kLeftWrist, "LeftHand"},
    {JR::kRightShoulder, "RightArm"}, {JR::kRightElbow, "RightForeArm"}, {JR::kRightWrist, "RightHand"},
    {JR::kLeftHip, "LeftUpLeg"},    {JR::kLeftKnee, "LeftLeg"},         {JR::kLeftAnkle, "LeftFoot"},
    {JR::kRightHip, "RightUpLeg"},  {JR::kRightKnee, "RightLeg"},       {JR::kRightAnkle, "RightFoot"},
    {JR::kCount, nullptr}};

const Preset kPresets[kSkeletonPresetCount] = {
    {"openxr_fb_body", "XR_BODY_JOINT_", "_FB", nullptr, kOpenXrFbRules, Span<const std::string_view>(kOpenXrFbJoints)},
    {"azure_kinect", "K4ABT_JOINT_", "", nullptr, kAzureKinectRules, Span<const std::string_view>(kAzureKinectJoints)},
    {"arkit_body", "", "", nullptr, kArKitRules, {}},
    {"mediapipe_pose", "", "", nullptr, kMediaPipeRules, Span<const std::string_view>(kMediaPipeJoints)},
    {"unreal_mannequin", "", "", nullptr, kUnrealRules, {}},
    {"mixamo", "mixamorig", "", "mixamorig", kMixamoRules, {}},
};

// [SECTION] Matching names

char fold(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool equal_folded(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (fold(a[i]) != fold(b[i])) return false;
  }
  return true;
}

bool starts_folded(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && equal_folded(s.substr(0, prefix.size()), prefix);
}

bool ends_folded(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && equal_folded(s.substr(s.size() - suffix.size()), suffix);
}

bool contains_folded(std::string_view s, std::string_view part) {
  for (std::size_t i = 0; i + part.size() <= s.size(); ++i) {
    if (equal_folded(s.substr(i, part.size()), part)) return true;
  }
  return false;
}

// True when `joint` is the preset's `documented` name: as it is, or inside the preset's
// decorations, after dropping a namespace ("mixamorig:LeftArm" -> "LeftArm").
bool names_joint(const Preset& p, std::string_view joint, std::string_view documented) {
  const std::size_t colon = joint.rfind(':');
  if (colon != std::string_view::npos) joint.remove_prefix(colon + 1);
  if (equal_folded(joint, documented)) return true;
  const std::string_view prefix(p.prefix), suffix(p.suffix);
  if ((prefix.empty() && suffix.empty()) || !starts_folded(joint, prefix) || !ends_folded(joint, suffix)) {
    return false;
  }
  std::string_view core = joint.substr(prefix.size(), joint.size() - prefix.size() - suffix.size());
  if (!core.empty() && core.front() == '_' && prefix.back() != '_') core.remove_prefix(1);  // "mixamorig_Hips"
  return equal_folded(core, documented);
}

int find_joint(const Preset& p, Span<const std::string_view> joints, std::string_view documented) {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (names_joint(p, joints[j], documented)) return static_cast<int>(j);
  }
  return -1;
}

// The joints of the first alternative of `rule` whose every joint is present; 0 when none is.
std::size_t resolve_rule(const Preset& p, Span<const std::string_view> joints, const RoleRule& rule,
                         std::int32_t (&found)[kMaxJointsPerRole]) {
  std::string_view rest(rule.joints);
  while (!rest.empty()) {
    const std::size_t bar = rest.find('|');
    std::string_view alternative = rest.substr(0, bar);
    rest = bar == std::string_view::npos ? std::string_view() : rest.substr(bar + 1);
    std::size_t n = 0;
    bool all = true;
    while (!alternative.empty() && n < kMaxJointsPerRole) {
      const std::size_t plus = alternative.find('+');
      found[n] = find_joint(p, joints, alternative.substr(0, plus));
      if (found[n] < 0) {
        all = false;
        break;
      }
      ++n;
      alternative = plus == std::string_view::npos ? std::string_view() : alternative.substr(plus + 1);
    }
    if (all && n > 0) return n;
  }
  return 0;
}

bool has_signature(const Preset& p, Span<const std::string_view> joints) {
  if (p.signature == nullptr) return true;
  for (std::string_view j : joints) {
    if (contains_folded(j, p.signature)) return true;
  }
  return false;
}

}  // namespace

const char* skeleton_preset_name(SkeletonPreset preset) {
  const int i = static_cast<int>(preset);
  return i >= 0 && i < kSkeletonPresetCount ? kPresets[i].name : "unknown";
}

bool skeleton_preset_from_name(std::string_view name, SkeletonPreset& out) {
  for (int i = 0; i < kSkeletonPresetCount; ++i) {
    if (name == kPresets[i].name) {
      out = static_cast<SkeletonPreset>(i);
      return true;
    }
  }
  return false;
}

Span<const std::string_view> skeleton_preset_joint_names(SkeletonPreset preset) {
  const int i = static_cast<int>(preset);
  return i >= 0 && i < kSkeletonPresetCount ? kPresets[i].joints_in_order : Span<const std::string_view>();
}

Status apply_skeleton_preset(SkeletonPreset preset, Span<const std::string_view> joint_names, RoleMap& inout) {
  const int i = static_cast<int>(preset);
  if (i < 0 || i >= kSkeletonPresetCount) return Status::kInvalidArgument;
  const Preset& p = kPresets[i];
  for (const RoleRule* rule = p.rules; rule->joints != nullptr; ++rule) {
    if (inout.has(rule->role)) continue;
    std::int32_t found[kMaxJointsPerRole];
    const std::size_t n = resolve_rule(p, joint_names, *rule, found);
    if (n > 0) inout.assign(rule->role, Span<const std::int32_t>(found, n));
  }
  return inout.has_required() ? Status::kOk : Status::kMissingRole;
}

bool detect_skeleton_preset(Span<const std::string_view> joint_names, SkeletonPreset& out) {
  for (int i = 0; i < kSkeletonPresetCount; ++i) {
    if (!has_signature(kPresets[i], joint_names)) continue;
    RoleMap roles;
    if (apply_skeleton_preset(static_cast<SkeletonPreset>(i), joint_names, roles) == Status::kOk) {
      out = static_cast<SkeletonPreset>(i);
      return true;
    }
  }
  return false;
}

}  // namespace labanseg
