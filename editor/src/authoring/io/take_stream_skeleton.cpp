#include "labanseg/authoring/io/take_stream_skeleton.h"

#include "labanseg/authoring/io/take_roles.h"

namespace labanseg {

TakeStreamSkeleton::TakeStreamSkeleton(const Take& take)
    : TakeStreamSkeleton(take, take_roles(take)) {}

TakeStreamSkeleton::TakeStreamSkeleton(const Take& take, const RoleMap& roles) : roles_(roles) {
  names_.reserve(take.skeleton.joints.size());
  for (const Joint& joint : take.skeleton.joints) names_.push_back(joint.name);
  skeleton_.joint_names = Span<const std::string_view>(names_.data(), names_.size());
  skeleton_.roles = &roles_;
  skeleton_.native_fps = take.fps;
}

}  // namespace labanseg
