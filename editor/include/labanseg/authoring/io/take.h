// The take model: a skeleton, its per-frame local transforms at the native rate, and forward
// kinematics to world positions and orientations (DESIGN.md, data flow).
//
// Conventions every loader converts to: world space is right-handed, Y up, lengths in metres,
// rotations as unit quaternions. A joint's world transform is its parent's world transform
// composed with its local transform (translation then rotation):
//   world_j = world_parent(j) * [local_j.translation, local_j.rotation].
// A joint's position is the origin of its frame (for ASF/AMC: the start of its bone).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace labanseg {

enum class TakeFormat { kBvh, kAsfAmc, kC3d, kGltf, kFbx };
const char* format_name(TakeFormat format);  // "BVH", "ASF/AMC", "C3D", "glTF", "FBX"

// How a source file stores a joint's motion, kept for `info` and for writers.
enum class Channel : std::uint8_t { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };
const char* channel_name(Channel channel);  // "Xposition", ...

struct Joint {
  std::string name;
  int parent = -1;  // index into Skeleton::joints (always smaller than this joint's), -1 for a root
  Eigen::Vector3d rest_translation = Eigen::Vector3d::Zero();  // metres, in the parent's frame
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // relative to the parent
  std::vector<Channel> channels;  // as stored in the source, in file order (may be empty)
};

struct Skeleton {
  std::vector<Joint> joints;  // parents come before children

  int joint_count() const { return static_cast<int>(joints.size()); }
  // Index of the joint called `name` (exact match), or -1.
  int find(std::string_view name) const;
};

struct LocalTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres, in the parent's frame
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

// One animation a file holds (an FBX animation stack, a glTF animation), listed by `labanseg
// info` so a user can choose one with --take NAME (LoadOptions::animation).
struct TakeAnimation {
  std::string name;
  double duration_s = 0.0;  // seconds, from the stack's start to its stop
  bool selected = false;    // the one this take was read from
};

// A gap in marker data: joint `joint` is missing on native frames [first, last] (0-based).
struct Gap {
  int joint = 0;
  int first = 0;
  int last = 0;
  bool filled = false;  // true when short enough to have been interpolated by the loader
};

struct Take {
  std::string source;  // path the take was read from
  TakeFormat format = TakeFormat::kBvh;
  Skeleton skeleton;
  double fps = 0.0;     // native frames per second
  int frame_count = 0;  // native frames
  // Local transforms, frame-major: local[frame * joint_count + joint].
  std::vector<LocalTransform> local;
  // Per frame and joint (same layout as `local`), 1 where the data is real or filled, 0 in an
  // unfilled gap. Empty means every sample is present (skeletal formats).
  std::vector<std::uint8_t> present;
  std::vector<Gap> gaps;           // every gap found, filled or not
  std::vector<std::string> notes;  // loader remarks a user should see (units assumed, ...)
  // Every animation of a file that can hold several (FBX stacks, glTF animations), in file
  // order; empty for formats with one motion per file.
  std::vector<TakeAnimation> animations;

  double duration_s() const { return frame_count > 1 ? (frame_count - 1) / fps : 0.0; }
  const LocalTransform& local_at(int frame, int joint) const {
    return local[static_cast<std::size_t>(frame) * skeleton.joints.size() + joint];
  }
  LocalTransform& local_at(int frame, int joint) {
    return local[static_cast<std::size_t>(frame) * skeleton.joints.size() + joint];
  }
  bool is_present(int frame, int joint) const {
    return present.empty() ||
           present[static_cast<std::size_t>(frame) * skeleton.joints.size() + joint] != 0;
  }
};

// World transforms of every joint for every frame, frame-major like Take::local.
struct WorldTracks {
  int frame_count = 0;
  int joint_count = 0;
  std::vector<Eigen::Vector3d> position;     // metres
  std::vector<Eigen::Quaterniond> rotation;  // unit quaternions

  const Eigen::Vector3d& position_at(int frame, int joint) const {
    return position[static_cast<std::size_t>(frame) * joint_count + joint];
  }
};

// Forward kinematics of one frame into `position`/`rotation` (resized to joint_count).
void forward_kinematics(const Take& take, int frame, std::vector<Eigen::Vector3d>& position,
                        std::vector<Eigen::Quaterniond>& rotation);
// Forward kinematics of every frame.
WorldTracks forward_kinematics(const Take& take);
// The inverse, for loaders that evaluate world transforms: each joint's local transform relative
// to its parent's world transform (world itself for a root). `position`, `rotation` and `local`
// hold skeleton.joint_count() entries; forward kinematics of `local` gives `position` back.
void local_from_world(const Skeleton& skeleton, const Eigen::Vector3d* position,
                      const Eigen::Quaterniond* rotation, LocalTransform* local);

// Throws InputError naming the problem when the take is not internally consistent
// (sizes, parent order, non-finite values, fps). Every loader calls it before returning.
void validate_take(const Take& take);

}  // namespace labanseg
