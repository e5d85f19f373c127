// Joint-role presets for the skeletons games get live (issue 20, "Live skeletons"): body
// tracking APIs and engine rigs whose joint names the naming families of detect_roles() would
// read wrongly or not at all. A preset maps each role to that source's own joints, by their
// documented names:
//
//   openxr_fb_body   OpenXR XR_FB_body_tracking, the 70 XrBodyJointFB joints (upper body:
//                    no legs). Names as the enum spells them ("XR_BODY_JOINT_LEFT_ARM_UPPER_FB")
//                    or without the prefix and suffix ("LEFT_ARM_UPPER").
//   azure_kinect     Azure Kinect Body Tracking, the 32 k4abt_joint_id_t joints ("PELVIS",
//                    "SHOULDER_LEFT", or "K4ABT_JOINT_SHOULDER_LEFT").
//   arkit_body       Apple ARKit ARSkeleton3D (ARSkeletonDefinition.defaultBody3D) joint names
//                    ("hips_joint", "left_arm_joint", "left_forearm_joint", "left_hand_joint").
//   mediapipe_pose   MediaPipe Pose, the 33 landmarks (positions only; no pelvis, sternum or
//                    head joint: the pelvis is the mean of the hips, the sternum the mean of the
//                    shoulders, the head the nose).
//   unreal_mannequin the Unreal Engine 4/5 mannequin ("pelvis", "spine_03"/"spine_05",
//                    "upperarm_l", "lowerarm_l", "hand_l", "thigh_l", "calf_l", "foot_l").
//   mixamo           Mixamo rigs ("mixamorig:LeftArm", any namespace).
//
// Names compare ignoring case and a namespace (everything up to the last ':'). Which joint a
// role takes, and why (a body-tracking "SHOULDER" is often the clavicle), is in the table in
// skeleton_presets.cpp.
#pragma once

#include <cstdint>
#include <string_view>

#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

enum class SkeletonPreset : std::uint8_t {
  kOpenXrFbBody,
  kAzureKinect,
  kArKitBody,
  kMediaPipePose,
  kUnrealMannequin,
  kMixamo,
  kCount
};
constexpr int kSkeletonPresetCount = static_cast<int>(SkeletonPreset::kCount);

// "openxr_fb_body", "azure_kinect", ... as in the header comment. Never null.
const char* skeleton_preset_name(SkeletonPreset preset);
bool skeleton_preset_from_name(std::string_view name, SkeletonPreset& out);

// The source's joints in the order it delivers them, for the sources that deliver joints by
// index (OpenXR FB: 70, Azure Kinect: 32, MediaPipe Pose: 33): use them as
// StreamSkeleton::joint_names when pushing the API's arrays as they come. Empty for the sources
// that name their joints themselves (ARKit, Unreal, Mixamo: pass their names).
Span<const std::string_view> skeleton_preset_joint_names(SkeletonPreset preset);

// Maps the preset's roles found in `joint_names` into `inout`, keeping roles already mapped
// there. Returns kOk when every required role is mapped afterwards, else kMissingRole. No
// allocation.
Status apply_skeleton_preset(SkeletonPreset preset, Span<const std::string_view> joint_names, RoleMap& inout);

// The first preset (in enum order) all of whose required roles `joint_names` holds; false when
// none does. detect_roles() applies it before its naming families.
bool detect_skeleton_preset(Span<const std::string_view> joint_names, SkeletonPreset& out);

}  // namespace labanseg
