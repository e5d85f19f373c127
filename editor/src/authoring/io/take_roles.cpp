#include "labanseg/authoring/io/take_roles.h"

#include <fstream>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {

namespace {

std::string joint_list(const Skeleton& skeleton) {
  std::string s;
  for (const Joint& j : skeleton.joints) {
    if (!s.empty()) s += ", ";
    s += j.name;
  }
  return s;
}

int joint_or_throw(const std::string& path, const Skeleton& skeleton, const std::string& name) {
  const int j = skeleton.find(name);
  if (j < 0) {
    throw InputError::in_file(path, "no joint named '" + name + "'; the take has: " +
                                        joint_list(skeleton));
  }
  return j;
}

}  // namespace

RoleMap read_role_map(const std::string& path, const Skeleton& skeleton) {
  const std::string text = read_file_bytes(path, 1 << 20);
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    throw InputError::in_file(path, "expected a JSON object {\"role\": \"joint\", ...}");
  }
  RoleMap map;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    JointRole role;
    if (!role_from_name(it.key(), role)) {
      std::string names;
      for (int r = 0; r < kRoleCount; ++r) {
        names += (r ? ", " : "") + std::string(role_name(static_cast<JointRole>(r)));
      }
      throw InputError::in_file(path, "unknown role '" + it.key() + "'; roles are: " + names);
    }
    std::vector<std::int32_t> joints;
    if (it.value().is_string()) {
      joints.push_back(joint_or_throw(path, skeleton, it.value().get<std::string>()));
    } else if (it.value().is_array()) {
      for (const auto& v : it.value()) {
        if (!v.is_string()) throw InputError::in_file(path, "role '" + it.key() + "': joint names must be strings");
        joints.push_back(joint_or_throw(path, skeleton, v.get<std::string>()));
      }
    } else {
      throw InputError::in_file(path, "role '" + it.key() + "': expected a joint name or a list");
    }
    if (!map.assign(role, Span<const std::int32_t>(joints.data(), joints.size()))) {
      throw InputError::in_file(path, "role '" + it.key() + "': give 1 to " +
                                          std::to_string(kMaxJointsPerRole) + " joints");
    }
  }
  return map;
}

RoleMap take_roles(const Take& take, const std::string& role_map_path, RoleSources* sources) {
  RoleMap roles = role_map_path.empty() ? RoleMap() : read_role_map(role_map_path, take.skeleton);
  if (sources != nullptr) {
    for (int r = 0; r < kRoleCount; ++r) {
      (*sources)[static_cast<std::size_t>(r)] =
          roles.count[r] > 0 ? RoleSource::kRolesFile : RoleSource::kMissing;
    }
  }
  std::vector<std::string_view> names;
  names.reserve(take.skeleton.joints.size());
  for (const Joint& j : take.skeleton.joints) names.emplace_back(j.name);
  detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  if (sources != nullptr) {
    for (int r = 0; r < kRoleCount; ++r) {
      RoleSource& s = (*sources)[static_cast<std::size_t>(r)];
      if (s == RoleSource::kMissing && roles.count[r] > 0) s = RoleSource::kDetected;
    }
  }
  return roles;
}

void require_roles(const Take& take, const RoleMap& roles, const std::string& role_map_path) {
  std::string missing;
  for (int r = 0; r < kRequiredRoleCount; ++r) {
    if (roles.count[r] == 0) {
      missing += (missing.empty() ? "" : ", ") + std::string(role_name(static_cast<JointRole>(r)));
    }
  }
  if (missing.empty()) return;
  const std::string hint = role_map_path.empty()
                               ? " (map them with --roles FILE.json)"
                               : " (neither detected nor in the roles file " + role_map_path + ")";
  throw InputError::in_file(take.source, "no joint found for role(s) " + missing + hint +
                                             "; the take has: " + joint_list(take.skeleton));
}

std::string describe_role(const Skeleton& skeleton, const RoleMap& roles, JointRole role,
                          RoleSource source) {
  const int r = static_cast<int>(role);
  std::string s = std::string(role_name(role)) + "=";
  if (roles.count[r] == 0) return s + "-";
  for (int k = 0; k < roles.count[r]; ++k) {
    if (k) s += "+";
    s += skeleton.joints[static_cast<std::size_t>(roles.joint[r][k])].name;
  }
  if (source == RoleSource::kRolesFile) s += " (from roles file)";
  return s;
}

const char* role_source_name(RoleSource source) {
  switch (source) {
    case RoleSource::kRolesFile: return "roles file";
    case RoleSource::kDetected: return "detected";
    case RoleSource::kMissing: break;
  }
  return "missing";
}

}  // namespace labanseg
