#include "labanseg/authoring/io/take.h"

#include <cmath>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

const char* format_name(TakeFormat format) {
  switch (format) {
    case TakeFormat::kBvh: return "BVH";
    case TakeFormat::kAsfAmc: return "ASF/AMC";
    case TakeFormat::kC3d: return "C3D";
    case TakeFormat::kGltf: return "glTF";
    case TakeFormat::kFbx: return "FBX";
  }
  return "unknown";
}

const char* channel_name(Channel channel) {
  switch (channel) {
    case Channel::kXposition: return "Xposition";
    case Channel::kYposition: return "Yposition";
    case Channel::kZposition: return "Zposition";
    case Channel::kXrotation: return "Xrotation";
    case Channel::kYrotation: return "Yrotation";
    case Channel::kZrotation: return "Zrotation";
  }
  return "unknown";
}

int Skeleton::find(std::string_view name) const {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

void forward_kinematics(const Take& take, int frame, std::vector<Eigen::Vector3d>& position,
                        std::vector<Eigen::Quaterniond>& rotation) {
  const int n = take.skeleton.joint_count();
  position.resize(static_cast<std::size_t>(n));
  rotation.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const LocalTransform& l = take.local_at(frame, j);
    const int parent = take.skeleton.joints[static_cast<std::size_t>(j)].parent;
    if (parent < 0) {
      position[j] = l.translation;
      rotation[j] = l.rotation;
    } else {
      position[j] = position[parent] + rotation[parent] * l.translation;
      rotation[j] = (rotation[parent] * l.rotation).normalized();
    }
  }
}

WorldTracks forward_kinematics(const Take& take) {
  WorldTracks tracks;
  tracks.frame_count = take.frame_count;
  tracks.joint_count = take.skeleton.joint_count();
  const std::size_t n = static_cast<std::size_t>(tracks.joint_count);
  tracks.position.resize(n * static_cast<std::size_t>(take.frame_count));
  tracks.rotation.resize(n * static_cast<std::size_t>(take.frame_count));
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> rotation;
  for (int f = 0; f < take.frame_count; ++f) {
    forward_kinematics(take, f, position, rotation);
    std::copy(position.begin(), position.end(), tracks.position.begin() + f * n);
    std::copy(rotation.begin(), rotation.end(), tracks.rotation.begin() + f * n);
  }
  return tracks;
}

void local_from_world(const Skeleton& skeleton, const Eigen::Vector3d* position,
                      const Eigen::Quaterniond* rotation, LocalTransform* local) {
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) {
      local[j].translation = position[j];
      local[j].rotation = rotation[j];
      continue;
    }
    const Eigen::Quaterniond inverse = rotation[parent].conjugate();
    local[j].translation = inverse * (position[j] - position[parent]);
    local[j].rotation = (inverse * rotation[j]).normalized();
  }
}

void validate_take(const Take& take) {
  const std::string& path = take.source;
  const int n = take.skeleton.joint_count();
  if (n == 0) throw InputError::in_file(path, "the take has no joints");
  if (!(take.fps > 0.0) || !std::isfinite(take.fps) || take.fps > 10000.0) {
    throw InputError::in_file(path, "frame rate " + std::to_string(take.fps) +
                                        " fps is not in (0, 10000]");
  }
  if (take.frame_count <= 0) throw InputError::in_file(path, "the take has no frames");
  for (int j = 0; j < n; ++j) {
    const Joint& joint = take.skeleton.joints[static_cast<std::size_t>(j)];
    if (joint.parent >= j || joint.parent < -1) {
      throw InputError::in_file(path, "joint '" + joint.name + "' has parent index " +
                                          std::to_string(joint.parent) + " (must precede it)");
    }
    if (!joint.rest_translation.allFinite() || !joint.rest_rotation.coeffs().allFinite()) {
      throw InputError::in_file(path, "joint '" + joint.name + "' has a non-finite rest pose");
    }
  }
  const std::size_t samples = static_cast<std::size_t>(n) * take.frame_count;
  if (take.local.size() != samples) {
    throw InputError::in_file(path, "internal: " + std::to_string(take.local.size()) +
                                        " local transforms for " + std::to_string(samples) +
                                        " joint samples");
  }
  if (!take.present.empty() && take.present.size() != samples) {
    throw InputError::in_file(path, "internal: presence mask has the wrong size");
  }
  for (std::size_t i = 0; i < samples; ++i) {
    const LocalTransform& l = take.local[i];
    if (!take.present.empty() && take.present[i] == 0) continue;
    if (!l.translation.allFinite() || !l.rotation.coeffs().allFinite()) {
      throw InputError::in_file(
          path, "non-finite value on frame " + std::to_string(i / n + 1) + " of joint '" +
                    take.skeleton.joints[i % n].name + "'");
    }
  }
}

}  // namespace labanseg
