// labanseg_skeleton_*: a skeleton description, validated and copied, with its role map.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_set>

#include "api_internal.h"

using namespace labanseg;
using namespace labanseg::plugin;

namespace {

// Copies an explicit role map into `out`, checking counts and joint indices (< joint_count).
labanseg_status copy_roles(const char* fn, const labanseg_role_map& in, int joint_count,
                           RoleMap& out) {
  for (int r = 0; r < kRoleCount; ++r) {
    const int count = in.count[r];
    if (count == 0) continue;
    if (count < 0 || count > kMaxJointsPerRole) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "roles->count[%d] (%s) is %d, expected 0..%d", r,
                  role_name(static_cast<JointRole>(r)), count, kMaxJointsPerRole);
    }
    for (int k = 0; k < count; ++k) {
      const int j = in.joint[r][k];
      if (j < 0 || j >= joint_count) {
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                    "roles->joint[%d][%d] (%s) is %d, expected 0..%d", r, k,
                    role_name(static_cast<JointRole>(r)), j, joint_count - 1);
      }
    }
    out.assign(static_cast<JointRole>(r),
               Span<const std::int32_t>(in.joint[r], static_cast<std::size_t>(count)));
  }
  return LABANSEG_OK;
}

}  // namespace

extern "C" {

labanseg_status labanseg_skeleton_create(const labanseg_skeleton_desc* desc,
                                         labanseg_skeleton* out) {
  static const char* const fn = "labanseg_skeleton_create";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    out->id = 0;
    if (desc == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc is NULL");
    if (desc->struct_size != sizeof(labanseg_skeleton_desc)) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "desc->struct_size is %u, expected %zu (sizeof(labanseg_skeleton_desc), ABI %u)",
                  desc->struct_size, sizeof(labanseg_skeleton_desc), LABANSEG_ABI_VERSION);
    }
    const int n = desc->joint_count;
    if (n < 1 || n > LABANSEG_MAX_JOINTS) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc->joint_count is %d, expected 1..%d", n,
                  LABANSEG_MAX_JOINTS);
    }
    if (desc->joint_names == nullptr)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc->joint_names is NULL");
    if (!(desc->native_fps > 0.0) || !std::isfinite(desc->native_fps) ||
        desc->native_fps > 1000.0) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "desc->native_fps is %g, expected (0, 1000] Hz", desc->native_fps);
    }
    auto skeleton = std::make_shared<SkeletonObject>();
    skeleton->native_fps = desc->native_fps;
    skeleton->names.reserve(static_cast<std::size_t>(n));
    std::unordered_set<std::string_view> seen;
    for (int j = 0; j < n; ++j) {
      const char* name = desc->joint_names[j];
      if (name == nullptr)
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc->joint_names[%d] is NULL", j);
      if (strnlen(name, LABANSEG_MAX_JOINT_NAME + 1) > LABANSEG_MAX_JOINT_NAME) {
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                    "desc->joint_names[%d] is longer than %d bytes", j, LABANSEG_MAX_JOINT_NAME);
      }
      if (*name == '\0')
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc->joint_names[%d] is empty", j);
      skeleton->names.emplace_back(name);
    }
    for (const std::string& s : skeleton->names) skeleton->name_views.emplace_back(s);
    for (int j = 0; j < n; ++j) {
      if (!seen.insert(skeleton->name_views[static_cast<std::size_t>(j)]).second) {
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                    "desc->joint_names[%d] '%s' repeats an earlier name", j,
                    skeleton->names[static_cast<std::size_t>(j)].c_str());
      }
    }
    skeleton->parents.assign(static_cast<std::size_t>(n), -1);
    if (desc->parents != nullptr) {
      for (int j = 0; j < n; ++j) {
        const int p = desc->parents[j];
        if (p < -1 || p >= n || p == j) {
          return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                      "desc->parents[%d] is %d, expected -1 or 0..%d but not %d", j, p, n - 1, j);
        }
        skeleton->parents[static_cast<std::size_t>(j)] = p;
      }
      for (int j = 0; j < n; ++j) {  // every chain reaches a root within n steps
        int p = j, steps = 0;
        while (p >= 0 && steps <= n) p = skeleton->parents[static_cast<std::size_t>(p)], ++steps;
        if (p >= 0)
          return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "desc->parents: joint %d is in a cycle",
                      j);
      }
    }
    if (desc->roles != nullptr) {
      if (const labanseg_status s = copy_roles(fn, *desc->roles, n, skeleton->roles);
          s != LABANSEG_OK)
        return s;
    }
    detect_roles(
        Span<const std::string_view>(skeleton->name_views.data(), skeleton->name_views.size()),
        skeleton->roles);
    out->id = add_handle(HandleKind::kSkeleton, std::move(skeleton));
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_skeleton_roles(labanseg_skeleton skeleton, labanseg_role_map* out) {
  static const char* const fn = "labanseg_skeleton_roles";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    const auto s =
        find_as<const SkeletonObject>(fn, "skeleton", HandleKind::kSkeleton, skeleton.id);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    for (int r = 0; r < kRoleCount; ++r) {
      out->count[r] = s->roles.count[r];
      for (int k = 0; k < kMaxJointsPerRole; ++k)
        out->joint[r][k] = k < s->roles.count[r] ? s->roles.joint[r][k] : -1;
    }
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_skeleton_joint_count(labanseg_skeleton skeleton, int32_t* out) {
  static const char* const fn = "labanseg_skeleton_joint_count";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    const auto s =
        find_as<const SkeletonObject>(fn, "skeleton", HandleKind::kSkeleton, skeleton.id);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    *out = static_cast<int32_t>(s->names.size());
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_skeleton_free(labanseg_skeleton skeleton) {
  return remove_handle("labanseg_skeleton_free", HandleKind::kSkeleton, skeleton.id);
}

}  // extern "C"
