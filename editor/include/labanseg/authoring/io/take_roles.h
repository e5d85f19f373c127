// Joint roles of a take: detected from names, overridden by an explicit role-map file.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "labanseg/authoring/io/take.h"
#include "labanseg/runtime/joint_roles.h"

namespace labanseg {

// Reads a role-map JSON file: {"left_wrist": "LeftHand", "pelvis": ["LASI", "RASI"], ...},
// keys as role_name() prints them, values one joint name or a list of up to four whose mean
// feeds the role. Throws InputError for unknown roles or joints (naming what exists).
RoleMap read_role_map(const std::string& path, const Skeleton& skeleton);

// Where a role of a take came from.
enum class RoleSource : std::uint8_t { kMissing, kDetected, kRolesFile };
using RoleSources = std::array<RoleSource, kRoleCount>;

// Roles of `take`: those of `role_map_path` (if not empty) first, the rest detected by name
// (detect_roles: naming families). `sources`, when given, receives where each role came from.
RoleMap take_roles(const Take& take, const std::string& role_map_path = "",
                   RoleSources* sources = nullptr);

// Throws InputError naming every missing required role and the joints the take has; with a
// `role_map_path`, the message names that file too (the roles were neither in it nor
// detected). One line.
void require_roles(const Take& take, const RoleMap& roles, const std::string& role_map_path = "");

// "left_wrist=LeftHand" or "pelvis=LASI+RASI+LPSI+RPSI"; "left_wrist=-" when unmapped; with
// `source` kRolesFile, " (from roles file)" follows.
std::string describe_role(const Skeleton& skeleton, const RoleMap& roles, JointRole role,
                          RoleSource source = RoleSource::kDetected);

// "roles file", "detected" or "missing".
const char* role_source_name(RoleSource source);

}  // namespace labanseg
