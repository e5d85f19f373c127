// The node hierarchy of an Assimp FBX scene with one animation stack bound to it, evaluated to
// world transforms at any time. Private to the io concern (fbx_loader.cpp).
//
// Assimp (pivots preserved) splits an FBX node X whose transform is more than T * R * S into a
// chain of helper nodes "X_$AssimpFbx$_Translation", "..._RotationOffset", "..._RotationPivot",
// "..._PreRotation", "..._Rotation", "..._PostRotation", "..._RotationPivotInverse", ...,
// ending in X itself (identity); multiplied in order they are FBX's transform chain
//   T * Roff * Rp * Rpre * R * Rpost^-1 * Rp^-1 * Soff * Sp * S * Sp^-1,
// and animation curves land on the helper they move. Two cases of Assimp 5.2 need care:
// - A node with only pre/post-rotations besides T, R, S gets ONE channel on X itself holding the
//   whole local transform (pre- and post-rotation baked in), while the static helpers stay in
//   the tree. The helpers of such a node are taken as identity, or the pre-rotation would count
//   twice.
// - That baked channel multiplies the post-rotation in (R * Rpost) where FBX divides it out
//   (R * Rpost^-1); the PostRotation helper holds Rpost^-1, so the channel's rotation is
//   corrected by two of it on the right.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

struct aiAnimation;
struct aiNodeAnim;
struct aiScene;

namespace labanseg {

struct FbxNode {
  std::string name;
  int parent = -1;  // index in FbxNodeTree::nodes(), -1 at the root
  Eigen::Affine3d rest = Eigen::Affine3d::Identity();  // static local transform, file units
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // rest = T * R * S, R part
  Eigen::Vector3d rest_scale = Eigen::Vector3d::Ones();               // and S (its diagonal)
  bool helper = false;                  // a "_$AssimpFbx$_" chain node
  int owner = -1;                       // helper: the FBX node it belongs to
  bool is_null = false;                 // FBX Null (an armature object, a locator)
  const aiNodeAnim* channel = nullptr;  // this stack's curves on this node
  bool keyed = false;                   // moved by the stack (itself or a helper)
  bool folded = false;                  // helper of a node with a baked channel
  Eigen::Quaterniond post_fix = Eigen::Quaterniond::Identity();  // see the header comment
};

class FbxNodeTree {
 public:
  // Flattens the scene's nodes (parents first) and binds `stack`'s channels to them by name.
  // Throws InputError naming `path` for a hierarchy too large or deep, a non-finite transform,
  // or channel keys out of order or not finite.
  FbxNodeTree(const aiScene& scene, const aiAnimation& stack, const std::string& path);

  const std::vector<FbxNode>& nodes() const { return nodes_; }
  int count() const { return static_cast<int>(nodes_.size()); }
  int unbound_channels() const { return unbound_; }  // channels naming no node (left out)

  // World transform of every node (file units and axes) at `ticks` (the stack's time units);
  // nullptr evaluates the rest pose (no channel applied). `world` is resized to count().
  void evaluate(const double* ticks, std::vector<Eigen::Affine3d>& world) const;

 private:
  std::vector<FbxNode> nodes_;
  int unbound_ = 0;
};

}  // namespace labanseg
