// FBX reader: FbxScene (Assimp, checks, conventions) -> one stack bound to the node tree
// (FbxNodeTree) -> the skeleton's joints -> world transforms per frame in the take's axes and
// metres -> local transforms (local_from_world). fbx_loader.h states the contract.
#include "labanseg/authoring/io/fbx_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <unordered_set>

#include <assimp/scene.h>

#include "fbx_node_tree.h"
#include "fbx_scene.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

constexpr double kDefaultFps = 30.0;  // when GlobalSettings states no rate

std::string stack_label(const aiAnimation& a, unsigned index) {
  return a.mName.length ? "'" + std::string(a.mName.C_Str()) + "'"
                        : "#" + std::to_string(index + 1);
}

double stack_seconds(const aiAnimation& a) {
  return a.mTicksPerSecond > 0.0 && std::isfinite(a.mDuration) ? a.mDuration / a.mTicksPerSecond
                                                               : 0.0;
}

// Names of the nodes that are skin-cluster links (bones of the file's skinned meshes).
std::unordered_set<std::string> skin_links(const aiScene& scene) {
  std::unordered_set<std::string> links;
  for (unsigned m = 0; scene.mMeshes != nullptr && m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    for (unsigned b = 0; mesh != nullptr && mesh->mBones != nullptr && b < mesh->mNumBones; ++b)
      if (mesh->mBones[b] != nullptr) links.insert(mesh->mBones[b]->mName.C_Str());
  }
  return links;
}

// The stack named `name` (empty: the first); fills take.animations with every stack.
unsigned choose_stack(const aiScene& scene, const std::string& name, std::size_t links,
                      const std::string& path, Take& take) {
  if (scene.mNumAnimations == 0 || scene.mAnimations == nullptr) {
    throw InputError::in_file(
        path, links > 0 ? "the file has a skeleton (" + std::to_string(links) +
                              " skinned bones) but no animation stack with curves"
                        : "the file has no skeleton and no animation (no skinned bones, no "
                          "animation stack with curves): a static model?");
  }
  unsigned chosen = name.empty() ? 0 : scene.mNumAnimations;
  std::string names;
  for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
    const aiAnimation* stack = scene.mAnimations[a];
    if (stack == nullptr)
      throw InputError::in_file(path, "animation stack " + std::to_string(a + 1) + " is missing");
    TakeAnimation entry;
    entry.name = stack->mName.C_Str();
    entry.duration_s = stack_seconds(*stack);
    if (chosen == scene.mNumAnimations && entry.name == name) chosen = a;
    char length[32];
    std::snprintf(length, sizeof length, " (%.2f s)", entry.duration_s);
    names += (a ? ", " : "") + stack_label(*stack, a) + length;
    take.animations.push_back(std::move(entry));
  }
  if (chosen == scene.mNumAnimations) {
    throw InputError::in_file(path,
                              "no animation stack named '" + name + "'; the file has: " + names);
  }
  take.animations[chosen].selected = true;
  return chosen;
}

// The joints, as node indices in node order (parents first): skin-cluster links and keyed nodes,
// then every non-helper node between one of them and its nearest selected ancestor.
std::vector<int> choose_joints(const std::unordered_set<std::string>& links,
                               const FbxNodeTree& tree, std::string& source) {
  const std::vector<FbxNode>& nodes = tree.nodes();
  std::vector<bool> joint(nodes.size(), false);
  const auto select = [&](bool take_nulls) {
    int found = 0;
    for (std::size_t i = 1; i < nodes.size(); ++i) {  // 0 is Assimp's RootNode
      const FbxNode& n = nodes[i];
      if (n.helper) continue;
      const bool keyed = n.keyed && (take_nulls || !n.is_null);
      if (keyed || links.count(n.name)) joint[i] = true, ++found;
    }
    return found;
  };
  source = links.empty() ? "animated nodes" : "skin-cluster links and animated nodes";
  if (select(false) == 0 && select(true) > 0) source = "animated Null nodes (nothing else moves)";
  for (std::size_t i = nodes.size(); i-- > 1;) {
    if (!joint[i]) continue;
    std::vector<int> between;
    int p = nodes[i].parent;
    for (; p > 0 && !joint[static_cast<std::size_t>(p)];
         p = nodes[static_cast<std::size_t>(p)].parent)
      if (!nodes[static_cast<std::size_t>(p)].helper) between.push_back(p);
    if (p > 0)
      for (int b : between) joint[static_cast<std::size_t>(b)] = true;
  }
  std::vector<int> out;
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (joint[i]) out.push_back(static_cast<int>(i));
  return out;
}

// World position (metres) and rotation of a node in the take's axes.
void to_take(const Eigen::Affine3d& world, const FbxConventions& c, Eigen::Vector3d& position,
             Eigen::Quaterniond& rotation) {
  position = c.metres_per_unit * (c.axes * world.translation());
  // The rotation of T * R * S: R's columns are the linear part's columns divided by their
  // lengths, exact for any scale without shear (1e-5 allows float32 files); a sheared transform (a
  // non-uniform scale under a rotated child) or a mirroring one (a negative scale) takes the polar
  // decomposition instead.
  const Eigen::Matrix3d linear = world.linear();
  Eigen::Matrix3d r = linear;
  for (int k = 0; k < 3; ++k) r.col(k) /= std::max(r.col(k).norm(), 1e-300);
  if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-5) ||
      r.determinant() < 0.0) {
    Eigen::Matrix3d scaling;
    world.computeRotationScaling(&r, &scaling);
  }
  rotation = Eigen::Quaterniond(c.axes * r * c.axes.transpose()).normalized();
}

}  // namespace

Take parse_fbx(const std::string& bytes, const std::string& path, const std::string& stack,
               std::uint64_t max_samples) {
  const FbxScene file(bytes, path);
  const aiScene& scene = file.scene();
  Take take;
  take.source = path;
  take.format = TakeFormat::kFbx;
  const std::unordered_set<std::string> links = skin_links(scene);
  const unsigned which = choose_stack(scene, stack, links.size(), path, take);
  const aiAnimation& anim = *scene.mAnimations[which];
  const std::string label = "animation stack " + stack_label(anim, which);
  const FbxNodeTree tree(scene, anim, path);

  std::string source;
  const std::vector<int> joints = choose_joints(links, tree, source);
  if (joints.empty()) {
    throw InputError::in_file(
        path, "the file has no skeleton: no node is a skin-cluster link or is moved by " + label);
  }

  // Frames: the stack's span in ticks (Assimp: frames at the file's rate, or seconds when it
  // states none), sampled on the file's frames.
  const double tps = anim.mTicksPerSecond;
  if (!(tps > 0.0) || !std::isfinite(tps) || !std::isfinite(anim.mDuration) ||
      anim.mDuration < 0.0) {
    throw InputError::in_file(path, label + " has no usable time base (" + std::to_string(tps) +
                                        " ticks per second, " + std::to_string(anim.mDuration) +
                                        " ticks long)");
  }
  take.fps = file.stated_fps() > 0.0 ? file.stated_fps() : kDefaultFps;
  const double span_s = anim.mDuration / tps;
  const double frames_real = std::floor(span_s * take.fps + 1e-6) + 1.0;
  if (!(frames_real * static_cast<double>(joints.size()) <= static_cast<double>(max_samples))) {
    throw InputError::in_file(path, label + " lasts " + std::to_string(span_s) +
                                        " s: " + std::to_string(frames_real) + " frames at " +
                                        std::to_string(take.fps) + " fps for " +
                                        std::to_string(joints.size()) + " joints exceed the " +
                                        std::to_string(max_samples) + " samples accepted");
  }
  take.frame_count = static_cast<int>(frames_real);

  // Skeleton.
  const std::vector<FbxNode>& nodes = tree.nodes();
  std::vector<int> joint_of(nodes.size(), -1);
  std::set<std::string> used_names;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const FbxNode& n = nodes[static_cast<std::size_t>(joints[j])];
    joint_of[static_cast<std::size_t>(joints[j])] = static_cast<int>(j);
    Joint joint;
    joint.name = n.name.empty() ? "node" + std::to_string(joints[j]) : n.name;
    if (!used_names.insert(joint.name).second) joint.name += "_" + std::to_string(joints[j]);
    int p = n.parent;
    while (p >= 0 && joint_of[static_cast<std::size_t>(p)] < 0)
      p = nodes[static_cast<std::size_t>(p)].parent;
    joint.parent = p >= 0 ? joint_of[static_cast<std::size_t>(p)] : -1;
    if (n.keyed) joint.channels = {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
    take.skeleton.joints.push_back(std::move(joint));
  }

  // Poses: the rest pose, then every frame.
  const FbxConventions& conventions = file.conventions();
  const std::size_t jn = joints.size();
  std::vector<Eigen::Affine3d> world;
  std::vector<Eigen::Vector3d> position(jn);
  std::vector<Eigen::Quaterniond> rotation(jn);
  std::vector<LocalTransform> pose(jn);
  const auto evaluate = [&](const double* ticks) {
    tree.evaluate(ticks, world);
    for (std::size_t j = 0; j < jn; ++j)
      to_take(world[static_cast<std::size_t>(joints[j])], conventions, position[j], rotation[j]);
    local_from_world(take.skeleton, position.data(), rotation.data(), pose.data());
  };
  evaluate(nullptr);
  for (std::size_t j = 0; j < jn; ++j) {
    take.skeleton.joints[j].rest_translation = pose[j].translation;
    take.skeleton.joints[j].rest_rotation = pose[j].rotation;
  }
  take.local.resize(jn * static_cast<std::size_t>(take.frame_count));
  for (int f = 0; f < take.frame_count; ++f) {
    const double ticks = f / take.fps * tps;
    evaluate(&ticks);
    std::copy(pose.begin(), pose.end(),
              take.local.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(f) * jn));
  }

  // Notes.
  char line[256];
  std::snprintf(line, sizeof line, "FBX %s %d.%d: %s (%u of %u), %.3f s, %zu joints from %s",
                file.binary() ? "binary" : "ASCII", file.version() / 1000,
                file.version() % 1000 / 100, label.c_str(), which + 1, scene.mNumAnimations, span_s,
                jn, source.c_str());
  take.notes.push_back(line);
  take.notes.push_back("FBX axes and units: " + conventions.description +
                       ", converted to Y up, metres");
  if (file.stated_fps() <= 0.0) {
    std::snprintf(line, sizeof line,
                  "the file states no frame rate (TimeMode default): sampled at %g fps",
                  kDefaultFps);
    take.notes.push_back(line);
  }
  if (tree.unbound_channels() > 0) {
    take.notes.push_back(std::to_string(tree.unbound_channels()) +
                         " animation channel(s) name no node and were left out");
  }
  validate_take(take);
  return take;
}

Take load_fbx(const std::string& path, const std::string& stack) {
  return parse_fbx(read_file_bytes(path, kFbxMaxBytes), path, stack);
}

}  // namespace labanseg
