// A take's skeleton as the runtime's stream segmenter reads it. StreamSkeleton holds views (the
// joint names, the role map); this owns what they point at, so a tool, a sample or a test that
// streams a take builds it in one line.
#pragma once

#include <string_view>
#include <vector>

#include "labanseg/authoring/io/take.h"
#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/stream_segmenter.h"

namespace labanseg {

class TakeStreamSkeleton {
 public:
  // The take's joints in its own order, the roles take_roles() detects, the take's native rate.
  // Throws InputError when the roles cannot be detected. The take must outlive this object (the
  // name views point into its joints).
  explicit TakeStreamSkeleton(const Take& take);
  // The same with roles given by the caller (a role map file, a test's own roles).
  TakeStreamSkeleton(const Take& take, const RoleMap& roles);
  // `skeleton` points into this object: neither copied nor moved.
  TakeStreamSkeleton(const TakeStreamSkeleton&) = delete;
  TakeStreamSkeleton& operator=(const TakeStreamSkeleton&) = delete;

  const StreamSkeleton& skeleton() const { return skeleton_; }
  const RoleMap& roles() const { return roles_; }

 private:
  std::vector<std::string_view> names_;
  RoleMap roles_;
  StreamSkeleton skeleton_;
};

}  // namespace labanseg
