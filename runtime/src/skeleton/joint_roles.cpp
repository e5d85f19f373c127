#include "labanseg/runtime/joint_roles.h"

#include "labanseg/runtime/skeleton_presets.h"

#include <cctype>
#include <cstdint>
#include <cstring>

namespace labanseg {
namespace {

constexpr const char* kRoleNames[kRoleCount] = {
    "sternum",        "head",        "pelvis",      "left_shoulder", "left_elbow",
    "left_wrist",     "right_shoulder", "right_elbow", "right_wrist", "left_hip",
    "left_knee",      "left_ankle",  "right_hip",   "right_knee",    "right_ankle"};

// ---------------------------------------------------------------------------------------------
// Names as naming families
// ---------------------------------------------------------------------------------------------
//
// A joint name is read as (side, part):
//   1. the namespace is dropped ("mixamorig:", "Daniel:": everything up to the last ':'), then
//      one rig prefix: "mixamorig" (glued or with '_', '-', ' '), "Character<N>_" (HumanIK),
//      "Bip<N> " / "Bip<N>_" (3ds Max Biped), "DEF-" / "DEF_" (Blender rigify), "J_Bip_" (VRM);
//      a VRM centre marker "C_" is dropped too;
//   2. the side: a single L/R letter set off by a separator at the end ("Hand_L", "hand.l",
//      "upper_arm.L") or at the start ("L_Hand", "l_hand", "Bip01 L Hand" after its prefix);
//      else, ignoring case and separators, "left"/"right" at the start or end ("LeftArm",
//      "ArmLeft"); else a glued l/r before a part that only sided joints have ("lhumerus",
//      "LELB", "lfoot": the rest must be a sided part below, so "lowerarm" stays unsided);
//   3. the part: what is left, lower case, separators '_', '.', '-', ' ' dropped, a trailing
//      number without leading zeros ("spine_03" -> "spine3", "neck_01" -> "neck1").
// A role then takes the first candidate below (best first) all of whose (side, part) terms
// name a joint; a term takes the first such joint in skeleton order. Synonyms per part:
//   shoulder (the gleno-humeral joint): humerus, arm, upperarm, uparm; then shoulder, sho (BVH
//     "LeftShoulder" / Bandai "Shoulder_L" is the clavicle, so LeftArm / UpperArm_L win);
//   elbow: radius, forearm, lowerarm, elbow, elb;   wrist: wrist, hand, the WRA+WRB bar, fin;
//   hip: femur, upleg, upperleg, thigh, hip (sided), the ASI+PSI markers;
//   knee: tibia, leg, lowerleg, shin, calf, knee, kne;   ankle: foot, ankle, ank;
//   sternum: thorax, the highest-numbered spine from spine2 up (Mixamo Spine2, Unreal spine_03;
//     not rigify's "spine.00N", whose highest is the head),
//     upperchest, chest, spine1, lowerneck, STRN, CLAV, neck;
//   head: head, upperneck, the four (or front two) head markers, neck;
//   pelvis: hips, pelvis, hip (unsided), root, the four (or front two) waist markers.
// CMU ASF joints sit at the start of their bone: lhumerus starts at the shoulder, lradius at
// the elbow, lwrist at the wrist. Plug-in Gait marker pairs are averaged (wrist bar, waist).

enum class Side : std::uint8_t { kNone, kLeft, kRight, kOwn };  // kOwn: the role's own side

struct Term {
  Side side;
  const char* part;  // folded; nullptr ends a candidate
};

// One way of feeding a role: up to four (side, part) terms whose mean position is the role.
struct Candidate {
  Term terms[kMaxJointsPerRole];
};

// Marks the sternum's "highest-numbered spine" candidate (see find_high_spine).
constexpr const char kHighSpine[] = "spine#";

// clang-format off
constexpr Side N = Side::kNone;
constexpr Side L = Side::kLeft;
constexpr Side R = Side::kRight;
constexpr Side O = Side::kOwn;
const Candidate kSternum[] = {{{{N, "thorax"}}}, {{{N, kHighSpine}}}, {{{N, "upperchest"}}},
    {{{N, "chest"}}}, {{{N, "spine1"}}}, {{{N, "lowerneck"}}}, {{{N, "strn"}}}, {{{N, "clav"}}},
    {{{N, "neck"}}}, {{{N, "neck1"}}}, {}};
const Candidate kHead[] = {{{{N, "head"}}}, {{{N, "upperneck"}}},
    {{{L, "fhd"}, {R, "fhd"}, {L, "bhd"}, {R, "bhd"}}}, {{{L, "fhd"}, {R, "fhd"}}},
    {{{N, "neck"}}}, {{{N, "neck1"}}}, {}};
const Candidate kPelvis[] = {{{{N, "hips"}}}, {{{N, "pelvis"}}}, {{{N, "hip"}}}, {{{N, "root"}}},
    {{{L, "asi"}, {R, "asi"}, {L, "psi"}, {R, "psi"}}},
    {{{L, "fwt"}, {R, "fwt"}, {L, "bwt"}, {R, "bwt"}}},
    {{{L, "asi"}, {R, "asi"}}}, {{{L, "fwt"}, {R, "fwt"}}}, {}};
const Candidate kShoulder[] = {{{{O, "humerus"}}}, {{{O, "arm"}}}, {{{O, "upperarm"}}},
    {{{O, "uparm"}}}, {{{O, "shoulder"}}}, {{{O, "sho"}}}, {}};
const Candidate kElbow[] = {{{{O, "radius"}}}, {{{O, "forearm"}}}, {{{O, "lowerarm"}}},
    {{{O, "elbow"}}}, {{{O, "elb"}}}, {}};
const Candidate kWrist[] = {{{{O, "wrist"}}}, {{{O, "hand"}}}, {{{O, "wra"}, {O, "wrb"}}},
    {{{O, "wra"}}}, {{{O, "fin"}}}, {}};
const Candidate kHip[] = {{{{O, "femur"}}}, {{{O, "upleg"}}}, {{{O, "upperleg"}}},
    {{{O, "thigh"}}}, {{{O, "hip"}}}, {{{O, "asi"}, {O, "psi"}}}, {{{O, "fwt"}, {O, "bwt"}}}, {}};
const Candidate kKnee[] = {{{{O, "tibia"}}}, {{{O, "leg"}}}, {{{O, "lowerleg"}}}, {{{O, "shin"}}},
    {{{O, "calf"}}}, {{{O, "knee"}}}, {{{O, "kne"}}}, {}};
const Candidate kAnkle[] = {{{{O, "foot"}}}, {{{O, "ankle"}}}, {{{O, "ank"}}}, {}};
// clang-format on

const Candidate* const kCandidates[kRoleCount] = {
    kSternum, kHead,     kPelvis,   kShoulder, kElbow,    kWrist,    kShoulder, kElbow,
    kWrist,   kHip,      kKnee,     kAnkle,    kHip,      kKnee,     kAnkle};

// The side of a role (kNone for the torso).
Side role_side(int r) {
  if (r >= static_cast<int>(JointRole::kLeftShoulder) && r <= static_cast<int>(JointRole::kLeftWrist))
    return Side::kLeft;
  if (r >= static_cast<int>(JointRole::kLeftHip) && r <= static_cast<int>(JointRole::kLeftAnkle))
    return Side::kLeft;
  if (r >= static_cast<int>(JointRole::kRightShoulder) && r <= static_cast<int>(JointRole::kRightWrist))
    return Side::kRight;
  if (r >= static_cast<int>(JointRole::kRightHip) && r <= static_cast<int>(JointRole::kRightAnkle))
    return Side::kRight;
  return Side::kNone;
}

constexpr std::size_t kFoldedCapacity = 64;

struct ParsedName {
  Side side = Side::kNone;
  char part[kFoldedCapacity] = {};
  bool blender_number = false;  // ends ".NNN" (Blender's chain suffix, rigify "spine.006")
};

bool is_separator(char c) { return c == '_' || c == '.' || c == '-' || c == ' '; }

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// True when `s` starts with `prefix`, ignoring case.
bool starts_with_nocase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (lower(s[i]) != prefix[i]) return false;
  }
  return true;
}

// Drops one rig prefix (step 1 above); never leaves the name empty.
std::string_view strip_rig_prefix(std::string_view s) {
  std::size_t cut = 0;
  if (starts_with_nocase(s, "mixamorig")) {
    cut = 9;
    if (cut < s.size() && is_separator(s[cut])) ++cut;
  } else if (starts_with_nocase(s, "character") || starts_with_nocase(s, "bip")) {
    std::size_t i = starts_with_nocase(s, "bip") ? 3 : 9;
    const std::size_t digits = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    const bool biped = digits == 3;
    if (i < s.size() && (s[i] == '_' || (biped && s[i] == ' ')) && (biped ? i > digits : true)) {
      cut = i + 1;
    }
  } else if (starts_with_nocase(s, "def-") || starts_with_nocase(s, "def_")) {
    cut = 4;
  } else if (starts_with_nocase(s, "j_bip_")) {
    cut = 6;
  }
  if (cut >= s.size()) return s;
  s = s.substr(cut);
  if (s.size() > 2 && (s[0] == 'C' || s[0] == 'c') && s[1] == '_') s = s.substr(2);  // VRM centre
  return s;
}

Side side_letter(char c) {
  if (c == 'l' || c == 'L') return Side::kLeft;
  if (c == 'r' || c == 'R') return Side::kRight;
  return Side::kNone;
}

// Parts that only sided joints have: a glued l/r before one of them is a side ("lhumerus").
bool is_sided_part(const char* part) {
  for (int r = 0; r < kRoleCount; ++r) {
    for (const Candidate* c = kCandidates[r]; c->terms[0].part != nullptr; ++c) {
      for (const Term& t : c->terms) {
        if (t.part != nullptr && t.side != Side::kNone && std::strcmp(t.part, part) == 0) {
          return true;
        }
      }
    }
  }
  return false;
}

// Lower-cases `s` without separators into `out` (at most kFoldedCapacity - 1 characters).
void fold(std::string_view s, char* out) {
  std::size_t n = 0;
  for (char c : s) {
    if (is_separator(c)) continue;
    if (n + 1 >= kFoldedCapacity) break;
    out[n++] = lower(c);
  }
  out[n] = '\0';
}

void parse_name(std::string_view name, ParsedName& out) {
  const std::size_t colon = name.rfind(':');
  if (colon != std::string_view::npos && colon + 1 < name.size()) name = name.substr(colon + 1);
  name = strip_rig_prefix(name);
  out.side = Side::kNone;
  const std::size_t size = name.size();
  out.blender_number = size > 4 && name[size - 4] == '.' &&
                       std::isdigit(static_cast<unsigned char>(name[size - 3])) &&
                       std::isdigit(static_cast<unsigned char>(name[size - 2])) &&
                       std::isdigit(static_cast<unsigned char>(name[size - 1]));
  if (name.size() > 2 && is_separator(name[name.size() - 2]) &&
      side_letter(name.back()) != Side::kNone) {
    out.side = side_letter(name.back());
    name = name.substr(0, name.size() - 2);
  } else if (name.size() > 2 && is_separator(name[1]) && side_letter(name[0]) != Side::kNone) {
    out.side = side_letter(name[0]);
    name = name.substr(2);
  }
  fold(name, out.part);
  std::size_t n = std::strlen(out.part);
  if (out.side == Side::kNone) {
    struct Word {
      const char* text;
      std::size_t length;
      Side side;
    };
    static constexpr Word kWords[] = {{"left", 4, Side::kLeft}, {"right", 5, Side::kRight}};
    for (const Word& w : kWords) {
      if (out.side != Side::kNone || n <= w.length) continue;
      if (std::strncmp(out.part, w.text, w.length) == 0) {
        std::memmove(out.part, out.part + w.length, n - w.length + 1);
        out.side = w.side;
      } else if (std::strcmp(out.part + n - w.length, w.text) == 0) {
        out.part[n - w.length] = '\0';
        out.side = w.side;
      }
    }
    n = std::strlen(out.part);
    if (out.side == Side::kNone && n > 1 && side_letter(out.part[0]) != Side::kNone &&
        is_sided_part(out.part + 1)) {
      out.side = side_letter(out.part[0]);
      std::memmove(out.part, out.part + 1, n);
      --n;
    }
  }
  // A trailing number loses its leading zeros: "spine03" -> "spine3".
  std::size_t digits = n;
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(out.part[digits - 1]))) --digits;
  std::size_t first = digits;
  while (first + 1 < n && out.part[first] == '0') ++first;
  if (first > digits) std::memmove(out.part + digits, out.part + first, n - first + 1);
}

int find_term(Span<const std::string_view> joint_names, Side side, const char* part) {
  ParsedName parsed;
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    parse_name(joint_names[j], parsed);
    if (parsed.side == side && std::strcmp(parsed.part, part) == 0) return static_cast<int>(j);
  }
  return -1;
}

// The unsided "spine<N>" joint with the highest N >= 2 (first in skeleton order on a tie).
int find_high_spine(Span<const std::string_view> joint_names) {
  ParsedName parsed;
  int best = -1;
  long best_number = 1;
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    parse_name(joint_names[j], parsed);
    if (parsed.side != Side::kNone || parsed.blender_number ||
        std::strncmp(parsed.part, "spine", 5) != 0) {
      continue;
    }
    const char* digits = parsed.part + 5;
    if (*digits == '\0' || std::strlen(digits) > 3) continue;
    long number = 0;
    bool ok = true;
    for (const char* p = digits; *p != '\0'; ++p) {
      ok = ok && std::isdigit(static_cast<unsigned char>(*p));
      number = number * 10 + (*p - '0');
    }
    if (ok && number > best_number) {
      best_number = number;
      best = static_cast<int>(j);
    }
  }
  return best;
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

Status detect_roles(Span<const std::string_view> joint_names, RoleMap& inout) {
  // A live source's skeleton (skeleton_presets.h) first: its documented joints, where the
  // naming families would take a clavicle for a shoulder or find no torso at all.
  SkeletonPreset preset;
  if (detect_skeleton_preset(joint_names, preset)) apply_skeleton_preset(preset, joint_names, inout);
  for (int r = 0; r < kRoleCount; ++r) {
    if (inout.count[r] > 0) continue;
    const Side own = role_side(r);
    for (const Candidate* c = kCandidates[r]; c->terms[0].part != nullptr; ++c) {
      std::int32_t found[kMaxJointsPerRole];
      std::size_t n = 0;
      bool all = true;
      for (; n < kMaxJointsPerRole && c->terms[n].part != nullptr; ++n) {
        const Term& t = c->terms[n];
        found[n] = t.part == kHighSpine
                       ? find_high_spine(joint_names)
                       : find_term(joint_names, t.side == Side::kOwn ? own : t.side, t.part);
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
  return inout.has_required() ? Status::kOk : Status::kMissingRole;
}

}  // namespace labanseg
