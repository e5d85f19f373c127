#include "fbx_node_tree.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include <assimp/scene.h>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {
namespace {

// Caps that keep a hostile file from asking for giant allocations or deep stacks.
constexpr std::size_t kMaxNodes = 200'000;
constexpr int kMaxDepth = 10'000;

constexpr std::string_view kHelperMarker = "_$AssimpFbx$_";

Eigen::Affine3d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return Eigen::Affine3d(e);
}

Eigen::Vector3d to_eigen(const aiVector3D& v) {
  return {v.x, v.y, v.z};
}
Eigen::Quaterniond to_eigen(const aiQuaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

bool is_null_node(const aiNode& node) {
  bool null = false;
  return node.mMetaData != nullptr && node.mMetaData->Get("IsNull", null) && null;
}

// Keys must be finite and in time order; Assimp sorts them, a corrupt file can still hold NaNs.
template <class Key>
void check_keys(const Key* keys, unsigned n, const std::string& what, const std::string& path) {
  if (n > 0 && keys == nullptr) throw InputError::in_file(path, what + " has keys without data");
  for (unsigned k = 0; k < n; ++k) {
    if (!std::isfinite(keys[k].mTime) || (k > 0 && keys[k].mTime < keys[k - 1].mTime)) {
      throw InputError::in_file(
          path, what + ": key " + std::to_string(k) + " has a time out of order or not finite");
    }
  }
}

bool finite(const aiVector3D& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const aiQuaternion& q) {
  return finite(aiVector3D(q.x, q.y, q.z)) && std::isfinite(q.w);
}

// The key interval holding `t` (clamped to the ends): keys k and k1, weight u of k1.
template <class Key>
void bracket(const Key* keys, unsigned n, double t, unsigned& k, unsigned& k1, double& u) {
  k = k1 = 0;
  u = 0.0;
  if (t <= keys[0].mTime) return;
  if (t >= keys[n - 1].mTime) {
    k = k1 = n - 1;
    return;
  }
  const Key* next =
      std::upper_bound(keys, keys + n, t, [](double v, const Key& key) { return v < key.mTime; });
  k1 = static_cast<unsigned>(next - keys);
  k = k1 - 1;
  const double dt = keys[k1].mTime - keys[k].mTime;
  u = dt > 0.0 ? (t - keys[k].mTime) / dt : 0.0;
}

Eigen::Vector3d sample(const aiVectorKey* keys, unsigned n, double t) {
  unsigned k, k1;
  double u;
  bracket(keys, n, t, k, k1, u);
  const Eigen::Vector3d a = to_eigen(keys[k].mValue), b = to_eigen(keys[k1].mValue);
  return a + u * (b - a);
}

Eigen::Quaterniond sample(const aiQuatKey* keys, unsigned n, double t) {
  unsigned k, k1;
  double u;
  bracket(keys, n, t, k, k1, u);
  Eigen::Quaterniond a = to_eigen(keys[k].mValue), b = to_eigen(keys[k1].mValue);
  if (!(a.norm() > 1e-12) || !(b.norm() > 1e-12)) return Eigen::Quaterniond::Identity();
  return a.normalized().slerp(u, b.normalized()).normalized();
}

// The local transform of a node under its channel at `t`: T * R * S, a component the channel
// does not key taken from the node's rest transform.
Eigen::Affine3d channel_local(const FbxNode& node, double t) {
  const aiNodeAnim& c = *node.channel;
  const Eigen::Vector3d translation =
      c.mNumPositionKeys ? sample(c.mPositionKeys, c.mNumPositionKeys, t) : node.rest.translation();
  const Eigen::Quaterniond rotation =
      c.mNumRotationKeys ? sample(c.mRotationKeys, c.mNumRotationKeys, t) * node.post_fix
                         : node.rest_rotation;
  const Eigen::Vector3d scale =
      c.mNumScalingKeys ? sample(c.mScalingKeys, c.mNumScalingKeys, t) : node.rest_scale;
  Eigen::Affine3d local = Eigen::Affine3d::Identity();
  local.translate(translation).rotate(rotation.normalized()).scale(scale);
  return local;
}

}  // namespace

FbxNodeTree::FbxNodeTree(const aiScene& scene, const aiAnimation& stack, const std::string& path) {
  // Depth-first, parents first, with an explicit stack (a hostile file may nest deeply).
  struct Pending {
    const aiNode* node;
    int parent;
    int depth;
  };
  std::vector<Pending> pending{{scene.mRootNode, -1, 0}};
  while (!pending.empty()) {
    const Pending p = pending.back();
    pending.pop_back();
    if (p.node == nullptr) continue;
    if (nodes_.size() >= kMaxNodes || p.depth > kMaxDepth) {
      throw InputError::in_file(path, "the node hierarchy has more than " +
                                          std::to_string(kMaxNodes) + " nodes or is deeper than " +
                                          std::to_string(kMaxDepth));
    }
    FbxNode n;
    n.name = p.node->mName.C_Str();
    n.parent = p.parent;
    n.rest = to_eigen(p.node->mTransformation);
    if (!n.rest.matrix().allFinite()) {
      throw InputError::in_file(path, "node '" + n.name + "' has a transform that is not finite");
    }
    Eigen::Matrix3d rotation, scaling;
    n.rest.computeRotationScaling(&rotation, &scaling);
    n.rest_rotation = Eigen::Quaterniond(rotation).normalized();
    n.rest_scale = scaling.diagonal();
    n.helper = n.name.find(kHelperMarker) != std::string::npos;
    n.is_null = is_null_node(*p.node);
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(n));
    if (p.node->mNumChildren > 0 && p.node->mChildren == nullptr) continue;
    for (unsigned c = p.node->mNumChildren; c-- > 0;)
      pending.push_back({p.node->mChildren[c], index, p.depth + 1});
  }

  // Helpers belong to the FBX node their chain ends in: the first non-helper below them whose
  // name is the helper's prefix (each helper has that one child chain).
  for (int i = count() - 1; i >= 0; --i) {
    FbxNode& n = nodes_[static_cast<std::size_t>(i)];
    if (n.helper) continue;
    for (int p = n.parent; p >= 0 && nodes_[static_cast<std::size_t>(p)].helper;
         p = nodes_[static_cast<std::size_t>(p)].parent) {
      FbxNode& h = nodes_[static_cast<std::size_t>(p)];
      if (h.name.compare(0, h.name.find(kHelperMarker), n.name) != 0) break;
      h.owner = i;
    }
  }

  // Channels, by node name (Assimp names a channel after the node, or helper, it moves).
  std::unordered_map<std::string, int> by_name;
  for (int i = 0; i < count(); ++i) by_name.emplace(nodes_[static_cast<std::size_t>(i)].name, i);
  if (stack.mNumChannels > 0 && stack.mChannels == nullptr)
    throw InputError::in_file(path, "animation stack has no channel data");
  for (unsigned c = 0; c < stack.mNumChannels; ++c) {
    const aiNodeAnim* channel = stack.mChannels[c];
    if (channel == nullptr) continue;
    const std::string name = channel->mNodeName.C_Str();
    const auto found = by_name.find(name);
    if (found == by_name.end()) {
      ++unbound_;
      continue;
    }
    const std::string what = "curves of node '" + name + "'";
    check_keys(channel->mPositionKeys, channel->mNumPositionKeys, what, path);
    check_keys(channel->mRotationKeys, channel->mNumRotationKeys, what, path);
    check_keys(channel->mScalingKeys, channel->mNumScalingKeys, what, path);
    for (unsigned k = 0; k < channel->mNumPositionKeys; ++k)
      if (!finite(channel->mPositionKeys[k].mValue))
        throw InputError::in_file(path, what + ": a translation is not finite");
    for (unsigned k = 0; k < channel->mNumRotationKeys; ++k)
      if (!finite(channel->mRotationKeys[k].mValue))
        throw InputError::in_file(path, what + ": a rotation is not finite");
    for (unsigned k = 0; k < channel->mNumScalingKeys; ++k)
      if (!finite(channel->mScalingKeys[k].mValue))
        throw InputError::in_file(path, what + ": a scaling is not finite");
    FbxNode& n = nodes_[static_cast<std::size_t>(found->second)];
    n.channel = channel;
  }

  // Which nodes move, and the baked-channel cases of the header comment.
  for (FbxNode& n : nodes_) {
    if (n.channel == nullptr) continue;
    n.keyed = true;
    if (n.helper && n.owner >= 0) nodes_[static_cast<std::size_t>(n.owner)].keyed = true;
  }
  for (FbxNode& h : nodes_) {
    if (!h.helper || h.owner < 0) continue;
    FbxNode& owner = nodes_[static_cast<std::size_t>(h.owner)];
    if (owner.channel == nullptr) continue;
    h.folded = true;
    if (h.name.size() >= 12 && h.name.compare(h.name.size() - 12, 12, "PostRotation") == 0) {
      const Eigen::Quaterniond inverse_post(h.rest.rotation());
      owner.post_fix = (inverse_post * inverse_post).normalized();
    }
  }
}

void FbxNodeTree::evaluate(const double* ticks, std::vector<Eigen::Affine3d>& world) const {
  world.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const FbxNode& n = nodes_[i];
    Eigen::Affine3d local = n.rest;
    if (ticks != nullptr && n.folded) local = Eigen::Affine3d::Identity();
    if (ticks != nullptr && n.channel != nullptr) local = channel_local(n, *ticks);
    world[i] = n.parent >= 0 ? world[static_cast<std::size_t>(n.parent)] * local : local;
  }
}

}  // namespace labanseg
