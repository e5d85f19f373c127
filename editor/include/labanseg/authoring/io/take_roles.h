// Joint roles of a take: detected from names, overridden by an explicit role-map file.
#pragma once

#include <string>

#include "labanseg/authoring/io/take.h"
#include "labanseg/runtime/joint_roles.h"

namespace labanseg {

// Reads a role-map JSON file: {"left_wrist": "LeftHand", "pelvis": ["LASI", "RASI"], ...},
// keys as role_name() prints them, values one joint name or a list of up to four whose mean
// feeds the role. Throws InputError for unknown roles or joints (naming what exists).
RoleMap read_role_map(const std::string& path, const Skeleton& skeleton);

// Roles of `take`: those of `role_map_path` (if not empty) first, the rest detected by name.
RoleMap take_roles(const Take& take, const std::string& role_map_path = "");

// Throws InputError naming every missing required role and the joints the take has.
void require_roles(const Take& take, const RoleMap& roles);

// "left_wrist=LeftHand" or "pelvis=LASI+RASI+LPSI+RPSI"; "left_wrist=-" when unmapped.
std::string describe_role(const Skeleton& skeleton, const RoleMap& roles, JointRole role);

}  // namespace labanseg
