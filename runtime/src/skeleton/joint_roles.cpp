#include "labanseg/runtime/joint_roles.h"

#include <cctype>
#include <cstring>

namespace labanseg {
namespace {

constexpr const char* kRoleNames[kRoleCount] = {
    "sternum",        "head",        "pelvis",      "left_shoulder", "left_elbow",
    "left_wrist",     "right_shoulder", "right_elbow", "right_wrist", "left_hip",
    "left_knee",      "left_ankle",  "right_hip",   "right_knee",    "right_ankle"};

// One way of feeding a role: up to four joint names whose mean position is the role.
struct Candidate {
  const char* names[kMaxJointsPerRole];
};

// Candidates per role, best first. Names are already folded (lower case, no '_', '.', ' ').
// Skeleton conventions: BVH "LeftShoulder" is the clavicle joint and "LeftArm" the
// gleno-humeral joint, so LeftArm wins for the shoulder role. CMU ASF joints sit at the
// start of their bone: lhumerus starts at the shoulder, lradius at the elbow, lwrist at
// the wrist. Plug-in Gait markers come last; a marker pair is averaged (wrist bar, waist).
// clang-format off
const Candidate kSternum[] = {{{"thorax"}}, {{"spine2"}}, {{"upperchest"}}, {{"chest"}},
    {{"spine3"}}, {{"spine1"}}, {{"lowerneck"}}, {{"strn"}}, {{"clav"}}, {{"neck"}}, {{}}};
const Candidate kHead[] = {{{"head"}}, {{"upperneck"}},
    {{"lfhd", "rfhd", "lbhd", "rbhd"}}, {{"lfhd", "rfhd"}}, {{"neck"}}, {{}}};
const Candidate kPelvis[] = {{{"hips"}}, {{"pelvis"}}, {{"hip"}}, {{"root"}},
    {{"lasi", "rasi", "lpsi", "rpsi"}}, {{"lfwt", "rfwt", "lbwt", "rbwt"}},
    {{"lasi", "rasi"}}, {{"lfwt", "rfwt"}}, {{}}};
const Candidate kLeftShoulder[] = {{{"lhumerus"}}, {{"leftarm"}}, {{"leftupperarm"}},
    {{"lupperarm"}}, {{"larm"}}, {{"lshoulder"}}, {{"leftshoulder"}}, {{"lsho"}}, {{}}};
const Candidate kLeftElbow[] = {{{"lradius"}}, {{"leftforearm"}}, {{"leftlowerarm"}},
    {{"lforearm"}}, {{"llowerarm"}}, {{"leftelbow"}}, {{"lelbow"}}, {{"lelb"}}, {{}}};
const Candidate kLeftWrist[] = {{{"lwrist"}}, {{"lefthand"}}, {{"leftwrist"}}, {{"lhand"}},
    {{"lwra", "lwrb"}}, {{"lwra"}}, {{"lfin"}}, {{}}};
const Candidate kRightShoulder[] = {{{"rhumerus"}}, {{"rightarm"}}, {{"rightupperarm"}},
    {{"rupperarm"}}, {{"rarm"}}, {{"rshoulder"}}, {{"rightshoulder"}}, {{"rsho"}}, {{}}};
const Candidate kRightElbow[] = {{{"rradius"}}, {{"rightforearm"}}, {{"rightlowerarm"}},
    {{"rforearm"}}, {{"rlowerarm"}}, {{"rightelbow"}}, {{"relbow"}}, {{"relb"}}, {{}}};
const Candidate kRightWrist[] = {{{"rwrist"}}, {{"righthand"}}, {{"rightwrist"}}, {{"rhand"}},
    {{"rwra", "rwrb"}}, {{"rwra"}}, {{"rfin"}}, {{}}};
const Candidate kLeftHip[] = {{{"lfemur"}}, {{"leftupleg"}}, {{"leftupperleg"}}, {{"leftthigh"}},
    {{"lthigh"}}, {{"lupleg"}}, {{"lefthip"}}, {{"lhip"}}, {{"lasi", "lpsi"}}, {{"lfwt", "lbwt"}}, {{}}};
const Candidate kLeftKnee[] = {{{"ltibia"}}, {{"leftleg"}}, {{"leftlowerleg"}}, {{"leftshin"}},
    {{"lshin"}}, {{"lleg"}}, {{"leftknee"}}, {{"lknee"}}, {{"lkne"}}, {{}}};
const Candidate kLeftAnkle[] = {{{"lfoot"}}, {{"leftfoot"}}, {{"leftankle"}}, {{"lankle"}},
    {{"lank"}}, {{}}};
const Candidate kRightHip[] = {{{"rfemur"}}, {{"rightupleg"}}, {{"rightupperleg"}}, {{"rightthigh"}},
    {{"rthigh"}}, {{"rupleg"}}, {{"righthip"}}, {{"rhip"}}, {{"rasi", "rpsi"}}, {{"rfwt", "rbwt"}}, {{}}};
const Candidate kRightKnee[] = {{{"rtibia"}}, {{"rightleg"}}, {{"rightlowerleg"}}, {{"rightshin"}},
    {{"rshin"}}, {{"rleg"}}, {{"rightknee"}}, {{"rknee"}}, {{"rkne"}}, {{}}};
const Candidate kRightAnkle[] = {{{"rfoot"}}, {{"rightfoot"}}, {{"rightankle"}}, {{"rankle"}},
    {{"rank"}}, {{}}};
// clang-format on

const Candidate* const kCandidates[kRoleCount] = {
    kSternum,   kHead,     kPelvis,    kLeftShoulder, kLeftElbow, kLeftWrist, kRightShoulder,
    kRightElbow, kRightWrist, kLeftHip, kLeftKnee,    kLeftAnkle, kRightHip,  kRightKnee,
    kRightAnkle};

// Lower-cases and drops separators, after stripping any namespace prefix ("mixamorig:",
// "Daniel:"). Writes at most `capacity - 1` characters.
void fold_name(std::string_view name, char* out, std::size_t capacity) {
  const std::size_t colon = name.rfind(':');
  if (colon != std::string_view::npos) name = name.substr(colon + 1);
  std::size_t n = 0;
  for (char c : name) {
    if (c == '_' || c == '.' || c == ' ' || c == '-') continue;
    if (n + 1 >= capacity) break;
    out[n++] = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  out[n] = '\0';
  // "mixamorig_LeftArm" and "mixamorigLeftArm" have no colon: drop that prefix too.
  constexpr const char kMixamo[] = "mixamorig";
  constexpr std::size_t kMixamoLength = sizeof(kMixamo) - 1;
  if (n > kMixamoLength && std::strncmp(out, kMixamo, kMixamoLength) == 0) {
    std::memmove(out, out + kMixamoLength, n - kMixamoLength + 1);
  }
}

constexpr std::size_t kFoldedCapacity = 64;

int find_folded(Span<const std::string_view> joint_names, const char* wanted) {
  char folded[kFoldedCapacity];
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    fold_name(joint_names[j], folded, kFoldedCapacity);
    if (std::strcmp(folded, wanted) == 0) return static_cast<int>(j);
  }
  return -1;
}

}  // namespace

const char* role_name(JointRole role) {
  const int r = static_cast<int>(role);
  return (r >= 0 && r < kRoleCount) ? kRoleNames[r] : "unknown";
}

bool role_from_name(std::string_view name, JointRole& out) {
  for (int r = 0; r < kRoleCount; ++r) {
    if (name == kRoleNames[r]) {
      out = static_cast<JointRole>(r);
      return true;
    }
  }
  return false;
}

JointRole mirrored_role(JointRole role) {
  switch (role) {
    case JointRole::kLeftShoulder: return JointRole::kRightShoulder;
    case JointRole::kLeftElbow: return JointRole::kRightElbow;
    case JointRole::kLeftWrist: return JointRole::kRightWrist;
    case JointRole::kRightShoulder: return JointRole::kLeftShoulder;
    case JointRole::kRightElbow: return JointRole::kLeftElbow;
    case JointRole::kRightWrist: return JointRole::kLeftWrist;
    case JointRole::kLeftHip: return JointRole::kRightHip;
    case JointRole::kLeftKnee: return JointRole::kRightKnee;
    case JointRole::kLeftAnkle: return JointRole::kRightAnkle;
    case JointRole::kRightHip: return JointRole::kLeftHip;
    case JointRole::kRightKnee: return JointRole::kLeftKnee;
    case JointRole::kRightAnkle: return JointRole::kLeftAnkle;
    default: return role;
  }
}

RoleMap::RoleMap() {
  for (int r = 0; r < kRoleCount; ++r) {
    count[r] = 0;
    for (int k = 0; k < kMaxJointsPerRole; ++k) joint[r][k] = -1;
  }
}

bool RoleMap::has_required() const {
  for (int r = 0; r < kRequiredRoleCount; ++r) {
    if (count[r] == 0) return false;
  }
  return true;
}

bool RoleMap::has_legs() const {
  for (int r = kRequiredRoleCount; r < kRoleCount; ++r) {
    if (count[r] == 0) return false;
  }
  return true;
}

bool RoleMap::assign(JointRole role, Span<const std::int32_t> joints) {
  const int r = static_cast<int>(role);
  if (r < 0 || r >= kRoleCount || joints.empty() || joints.size() > kMaxJointsPerRole) {
    return false;
  }
  count[r] = static_cast<std::int32_t>(joints.size());
  for (int k = 0; k < kMaxJointsPerRole; ++k) {
    joint[r][k] = k < count[r] ? joints[static_cast<std::size_t>(k)] : -1;
  }
  return true;
}

void detect_roles(Span<const std::string_view> joint_names, RoleMap& inout) {
  for (int r = 0; r < kRoleCount; ++r) {
    if (inout.count[r] > 0) continue;
    for (const Candidate* c = kCandidates[r]; c->names[0] != nullptr; ++c) {
      std::int32_t found[kMaxJointsPerRole];
      std::size_t n = 0;
      bool all = true;
      for (; n < kMaxJointsPerRole && c->names[n] != nullptr; ++n) {
        found[n] = find_folded(joint_names, c->names[n]);
        if (found[n] < 0) {
          all = false;
          break;
        }
      }
      if (all && inout.assign(static_cast<JointRole>(r), Span<const std::int32_t>(found, n))) {
        break;
      }
    }
  }
}

}  // namespace labanseg
