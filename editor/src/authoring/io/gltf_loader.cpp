// glTF 2.0 / GLB reader on tinygltf 2.7 (Debian's shared library; the implementation is not
// compiled here).
//
// Skeleton: the joints of the first skin (node indices), each parented to its nearest
// ancestor node that is also a joint; a joint with no joint ancestor is a root and the world
// transform of its node ancestors is baked into its local transform. Joints are ordered by
// depth in the node tree, so parents precede children. Without a skin, the nodes targeted by
// the animation's channels are the joints, with the same rule.
//
// Motion: one animation (named, or the first). Channels targeting translation, rotation or
// scale of a joint or of a joint's ancestor are sampled at `fps` from the earliest to the
// latest key time: LINEAR translations and scales interpolate linearly, rotations slerp,
// STEP holds the previous key, CUBICSPLINE uses the value elements (tangents ignored) as
// LINEAR does. Per frame, every node's world transform is composed along the node tree
// (translation, rotation, per-axis scale; exact for uniform scale) and each joint's local
// transform is its world transform relative to its parent joint's, so the take's forward
// kinematics reproduces the joints' glTF world positions. glTF is Y-up in metres already.
#include "labanseg/authoring/io/gltf_loader.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <vector>

#include <tiny_gltf.h>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

// Caps that keep a hostile file from asking for giant allocations.
constexpr std::size_t kMaxKeys = 10'000'000;       // elements of one accessor
constexpr std::int64_t kMaxFrames = 10'000'000;    // resampled frames
constexpr std::size_t kMaxJoints = 10000;

// A node transform: translation, rotation, per-axis scale.
struct Trs {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
};

// parent * child, composing scale per axis (exact when the parent's scale is uniform).
Trs compose(const Trs& parent, const Trs& child) {
  Trs out;
  out.t = parent.t + parent.r * parent.s.cwiseProduct(child.t);
  out.r = (parent.r * child.r).normalized();
  out.s = parent.s.cwiseProduct(child.s);
  return out;
}

bool uniform(const Eigen::Vector3d& s) {
  return std::abs(s.x() - s.y()) <= 1e-6 * std::abs(s.x()) &&
         std::abs(s.x() - s.z()) <= 1e-6 * std::abs(s.x());
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& path) : model_(model), path_(path) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError::in_file(path_, what); }

  std::string node_label(int node) const {
    const std::string& name = model_.nodes[static_cast<std::size_t>(node)].name;
    return "node " + std::to_string(node) + (name.empty() ? "" : " '" + name + "'");
  }

  // The node's rest transform from its TRS properties or its matrix.
  Trs rest(int node) const {
    const tinygltf::Node& n = model_.nodes[static_cast<std::size_t>(node)];
    Trs trs;
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16)
        fail(node_label(node) + ": matrix has " + std::to_string(n.matrix.size()) +
             " numbers (expected 16)");
      Eigen::Matrix4d m;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r)
          m(r, c) = n.matrix[static_cast<std::size_t>(4 * c + r)];  // column-major
      }
      if (!m.allFinite()) fail(node_label(node) + ": matrix holds a non-finite number");
      const Eigen::Affine3d a(m);
      Eigen::Matrix3d rotation, scaling;
      a.computeRotationScaling(&rotation, &scaling);
      trs.t = a.translation();
      trs.r = Eigen::Quaterniond(rotation).normalized();
      trs.s = scaling.diagonal();
      return trs;
    }
    if (!n.translation.empty()) {
      if (n.translation.size() != 3) fail(node_label(node) + ": translation needs 3 numbers");
      trs.t = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4) fail(node_label(node) + ": rotation needs 4 numbers");
      trs.r = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      if (!(trs.r.norm() > 1e-12)) fail(node_label(node) + ": rotation is not a unit quaternion");
      trs.r.normalize();
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3) fail(node_label(node) + ": scale needs 3 numbers");
      trs.s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    }
    if (!trs.t.allFinite() || !trs.r.coeffs().allFinite() || !trs.s.allFinite()) {
      fail(node_label(node) + ": transform holds a non-finite number");
    }
    return trs;
  }

  // Accessor `index` as `components` doubles per element. Float data, or (when
  // `allow_normalized`) normalised integers as the glTF spec decodes them.
  std::vector<double> read(int index, int type, int components, bool allow_normalized,
                           const std::string& what) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
      fail(what + ": accessor " + std::to_string(index) + " is out of range (the file has " +
           std::to_string(model_.accessors.size()) + " accessors)");
    }
    const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
    const std::string label = what + ": accessor " + std::to_string(index);
    if (a.type != type)
      fail(label + " has the wrong element type (expected " + std::to_string(components) +
           " components)");
    if (a.sparse.isSparse) fail(label + " is sparse, which this reader does not support");
    if (a.count > kMaxKeys)
      fail(label + " has " + std::to_string(a.count) + " elements, more than the " +
           std::to_string(kMaxKeys) + " accepted");
    const std::size_t n = a.count * static_cast<std::size_t>(components);
    std::vector<double> out(n, 0.0);
    if (a.bufferView < 0) return out;  // the spec: all zeros
    if (static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size()) {
      fail(label + " names buffer view " + std::to_string(a.bufferView) +
           ", out of range (the file has " + std::to_string(model_.bufferViews.size()) + ")");
    }
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size()) {
      fail(label + ": buffer view " + std::to_string(a.bufferView) + " names buffer " +
           std::to_string(view.buffer) + ", out of range");
    }
    const std::vector<unsigned char>& data =
        model_.buffers[static_cast<std::size_t>(view.buffer)].data;
    const int component_size =
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    const int stride = a.ByteStride(view);
    if (component_size <= 0 || stride <= 0)
      fail(label + " has an invalid component type or byte stride");
    const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (!is_float && !(allow_normalized && a.normalized && component_size <= 2)) {
      fail(label + " must hold floats" +
           (allow_normalized ? " or normalised 8/16-bit integers" : ""));
    }
    if (a.count == 0) return out;
    const std::uint64_t element_bytes =
        static_cast<std::uint64_t>(component_size) * static_cast<std::uint64_t>(components);
    const std::uint64_t span = (a.count - 1) * static_cast<std::uint64_t>(stride) + element_bytes;
    const std::uint64_t in_view = static_cast<std::uint64_t>(a.byteOffset) + span;
    const std::uint64_t view_end = static_cast<std::uint64_t>(view.byteOffset) + view.byteLength;
    if (in_view > view.byteLength || view_end > data.size()) {
      fail(label + " reads bytes " + std::to_string(a.byteOffset) + ".." + std::to_string(in_view) +
           " of buffer view " + std::to_string(a.bufferView) + " (" +
           std::to_string(view.byteLength) + " bytes at offset " + std::to_string(view.byteOffset) +
           " of a " + std::to_string(data.size()) + "-byte buffer): out of range");
    }
    const unsigned char* base = data.data() + view.byteOffset + a.byteOffset;
    for (std::size_t e = 0; e < a.count; ++e) {
      const unsigned char* element = base + e * static_cast<std::size_t>(stride);
      for (int c = 0; c < components; ++c) {
        const unsigned char* p = element + c * component_size;
        double v = 0.0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            v = f;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t i;
            std::memcpy(&i, p, 1);
            v = std::max(i / 127.0, -1.0);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = *p / 255.0;
            break;
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t i;
            std::memcpy(&i, p, 2);
            v = std::max(i / 32767.0, -1.0);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t i;
            std::memcpy(&i, p, 2);
            v = i / 65535.0;
            break;
          }
          default:
            fail(label + " has an unsupported component type");
        }
        if (!std::isfinite(v))
          fail(label + " element " + std::to_string(e) + " is not a finite number");
        out[e * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] = v;
      }
    }
    return out;
  }

 private:
  const tinygltf::Model& model_;
  std::string path_;
};

enum class Property { kTranslation, kRotation, kScale };
enum class Interpolation { kLinear, kStep, kCubic };

// One animation channel, decoded.
struct Track {
  int node = -1;
  Property property = Property::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  int components = 3;
  std::vector<double> times;   // seconds, non-decreasing
  std::vector<double> values;  // components per key (value elements only)

  Eigen::Vector4d value(std::size_t k) const {
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int c = 0; c < components; ++c)
      v[c] = values[k * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)];
    return v;
  }

  // Applies the track's value at time `t` (seconds) to `trs`.
  void apply(double t, Trs& trs) const {
    std::size_t k = 0, k1 = 0;
    double u = 0.0;
    if (t <= times.front()) {
      k = k1 = 0;
    } else if (t >= times.back()) {
      k = k1 = times.size() - 1;
    } else {
      k1 =
          static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      k = k1 - 1;
      const double dt = times[k1] - times[k];
      u = dt > 0.0 ? (t - times[k]) / dt : 0.0;
      if (interpolation == Interpolation::kStep) k1 = k, u = 0.0;
    }
    const Eigen::Vector4d a = value(k), b = value(k1);
    if (property == Property::kRotation) {
      Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
      if (qa.norm() < 1e-12 || qb.norm() < 1e-12) return;  // degenerate key: keep the rest value
      qa.normalize();
      qb.normalize();
      trs.r = qa.slerp(u, qb).normalized();
    } else {
      const Eigen::Vector3d v = (a + u * (b - a)).head<3>();
      (property == Property::kTranslation ? trs.t : trs.s) = v;
    }
  }
};

bool ignore_images(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                   const unsigned char*, int, void*) {
  return true;  // takes need no textures; skipping them also keeps decoding out of reach
}

tinygltf::Model parse_model(const std::string& bytes, const std::string& path) {
  if (bytes.size() > UINT_MAX)
    throw InputError::in_file(path, "file too large for the glTF reader");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_images, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string base_dir = parent.empty() ? std::string(".") : parent.string();
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(bytes.size()), base_dir)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                          static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) {
    std::string message = err.empty() ? "tinygltf could not read the file" : err;
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw InputError::in_file(path, (binary ? "GLB: " : "glTF: ") + message);
  }
  return model;
}

}  // namespace

Take parse_gltf(const std::string& bytes, const std::string& path, const std::string& animation,
                double fps, std::uint64_t max_samples) {
  if (!(fps > 0.0) || !(fps <= 10000.0)) {
    throw InputError::in_file(
        path, "resampling rate " + std::to_string(fps) + " fps is not in (0, 10000]");
  }
  const tinygltf::Model model = parse_model(bytes, path);
  const GltfReader reader(model, path);
  const int node_count = static_cast<int>(model.nodes.size());

  // The animation.
  if (model.animations.empty()) reader.fail("the file has no animation");
  std::size_t which = 0;
  if (!animation.empty()) {
    which = model.animations.size();
    std::string names;
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
      if (model.animations[a].name == animation) which = a;
      names += (a ? ", " : "") + (model.animations[a].name.empty()
                                      ? "#" + std::to_string(a)
                                      : "'" + model.animations[a].name + "'");
    }
    if (which == model.animations.size())
      reader.fail("no animation named '" + animation + "'; the file has: " + names);
  }
  const tinygltf::Animation& anim = model.animations[which];
  const std::string anim_label =
      "animation " + (anim.name.empty() ? "#" + std::to_string(which) : "'" + anim.name + "'");

  // Node tree: parent of each node, depth.
  std::vector<int> parent(static_cast<std::size_t>(node_count), -1);
  for (int n = 0; n < node_count; ++n) {
    for (int c : model.nodes[static_cast<std::size_t>(n)].children) {
      if (c < 0 || c >= node_count)
        reader.fail(reader.node_label(n) + " has child " + std::to_string(c) + ", out of range");
      if (parent[static_cast<std::size_t>(c)] != -1 || c == n)
        reader.fail(reader.node_label(c) + " has more than one parent");
      parent[static_cast<std::size_t>(c)] = n;
    }
  }
  std::vector<int> depth(static_cast<std::size_t>(node_count), 0);
  for (int n = 0; n < node_count; ++n) {
    int d = 0;
    for (int p = parent[static_cast<std::size_t>(n)]; p >= 0;
         p = parent[static_cast<std::size_t>(p)]) {
      if (++d > node_count)
        reader.fail(reader.node_label(n) + " is part of a cycle in the node tree");
    }
    depth[static_cast<std::size_t>(n)] = d;
  }

  // Tracks of the animation.
  std::vector<Track> tracks;
  for (std::size_t c = 0; c < anim.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = anim.channels[c];
    const std::string label = anim_label + " channel " + std::to_string(c);
    Track track;
    if (channel.target_path == "translation")
      track.property = Property::kTranslation;
    else if (channel.target_path == "rotation")
      track.property = Property::kRotation, track.components = 4;
    else if (channel.target_path == "scale")
      track.property = Property::kScale;
    else
      continue;  // morph weights and extensions do not move joints
    if (channel.target_node < 0) continue;
    if (channel.target_node >= node_count)
      reader.fail(label + " targets node " + std::to_string(channel.target_node) +
                  ", out of range");
    if (channel.sampler < 0 || static_cast<std::size_t>(channel.sampler) >= anim.samplers.size()) {
      reader.fail(label + " names sampler " + std::to_string(channel.sampler) + ", out of range");
    }
    const tinygltf::AnimationSampler& sampler =
        anim.samplers[static_cast<std::size_t>(channel.sampler)];
    if (sampler.interpolation == "STEP")
      track.interpolation = Interpolation::kStep;
    else if (sampler.interpolation == "CUBICSPLINE")
      track.interpolation = Interpolation::kCubic;
    else if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty())
      track.interpolation = Interpolation::kLinear;
    else
      reader.fail(label + ": unknown interpolation '" + sampler.interpolation + "'");
    track.node = channel.target_node;
    track.times = reader.read(sampler.input, TINYGLTF_TYPE_SCALAR, 1, false, label + " input");
    const int type = track.components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
    std::vector<double> out = reader.read(sampler.output, type, track.components,
                                          track.property == Property::kRotation, label + " output");
    const std::size_t keys = track.times.size();
    if (keys == 0) reader.fail(label + " has no keys");
    for (std::size_t k = 1; k < keys; ++k) {
      if (track.times[k] < track.times[k - 1]) {
        reader.fail(label + ": key times decrease at key " + std::to_string(k) + " (" +
                    std::to_string(track.times[k - 1]) + " s then " +
                    std::to_string(track.times[k]) + " s)");
      }
    }
    const std::size_t per_key = track.interpolation == Interpolation::kCubic ? 3 : 1;
    const std::size_t comps = static_cast<std::size_t>(track.components);
    if (out.size() != keys * per_key * comps) {
      reader.fail(label + " has " + std::to_string(out.size() / comps) + " output values for " +
                  std::to_string(keys) + " keys (expected " + std::to_string(keys * per_key) + ")");
    }
    if (per_key == 3) {  // (in-tangent, value, out-tangent) per key: keep the values
      track.values.resize(keys * comps);
      for (std::size_t k = 0; k < keys; ++k) {
        std::copy_n(out.begin() + static_cast<std::ptrdiff_t>((3 * k + 1) * comps), comps,
                    track.values.begin() + static_cast<std::ptrdiff_t>(k * comps));
      }
    } else {
      track.values = std::move(out);
    }
    tracks.push_back(std::move(track));
  }
  if (tracks.empty()) reader.fail(anim_label + " has no translation, rotation or scale channels");

  // Joints: the first skin's, or the animated nodes.
  std::vector<int> joints;
  std::string source;
  if (!model.skins.empty()) {
    const tinygltf::Skin& skin = model.skins.front();
    source = "skin " + (skin.name.empty() ? std::string("0") : "'" + skin.name + "'");
    std::set<int> seen;
    for (int j : skin.joints) {
      if (j < 0 || j >= node_count)
        reader.fail(source + " lists joint node " + std::to_string(j) + ", out of range");
      if (!seen.insert(j).second) reader.fail(source + " lists " + reader.node_label(j) + " twice");
      joints.push_back(j);
    }
    if (joints.empty()) reader.fail(source + " has no joints");
  } else {
    source = "the animated nodes (no skin)";
    std::set<int> animated;
    for (const Track& t : tracks) animated.insert(t.node);
    joints.assign(animated.begin(), animated.end());
  }
  if (joints.size() > kMaxJoints)
    reader.fail(std::to_string(joints.size()) + " joints, more than the " +
                std::to_string(kMaxJoints) + " accepted");
  std::stable_sort(joints.begin(), joints.end(), [&](int a, int b) {
    return depth[static_cast<std::size_t>(a)] < depth[static_cast<std::size_t>(b)];
  });
  std::vector<int> joint_of(static_cast<std::size_t>(node_count), -1);
  for (std::size_t j = 0; j < joints.size(); ++j)
    joint_of[static_cast<std::size_t>(joints[j])] = static_cast<int>(j);

  // Nodes whose transform matters: the joints and their ancestors, shallowest first.
  std::vector<int> relevant;
  {
    std::vector<bool> mark(static_cast<std::size_t>(node_count), false);
    for (int j : joints) {
      for (int n = j; n >= 0 && !mark[static_cast<std::size_t>(n)];
           n = parent[static_cast<std::size_t>(n)]) {
        mark[static_cast<std::size_t>(n)] = true;
      }
    }
    for (int n = 0; n < node_count; ++n) {
      if (mark[static_cast<std::size_t>(n)]) relevant.push_back(n);
    }
    std::stable_sort(relevant.begin(), relevant.end(), [&](int a, int b) {
      return depth[static_cast<std::size_t>(a)] < depth[static_cast<std::size_t>(b)];
    });
  }
  std::vector<Trs> rest(static_cast<std::size_t>(node_count));
  for (int n : relevant) rest[static_cast<std::size_t>(n)] = reader.rest(n);
  std::vector<std::vector<const Track*>> tracks_of(static_cast<std::size_t>(node_count));
  double t0 = INFINITY, t1 = -INFINITY;
  for (const Track& t : tracks) {
    tracks_of[static_cast<std::size_t>(t.node)].push_back(&t);
    if (std::find(relevant.begin(), relevant.end(), t.node) == relevant.end()) continue;
    t0 = std::min(t0, t.times.front());
    t1 = std::max(t1, t.times.back());
  }
  if (!(t0 <= t1)) reader.fail(anim_label + " animates none of the joints of " + source);
  const double frames_real = std::floor((t1 - t0) * fps + 1e-6) + 1.0;
  if (!(frames_real <= static_cast<double>(kMaxFrames)) ||
      frames_real * static_cast<double>(joints.size()) > static_cast<double>(max_samples)) {
    reader.fail(anim_label + " lasts " + std::to_string(t1 - t0) +
                " s: " + std::to_string(frames_real) + " frames at " + std::to_string(fps) +
                " fps for " + std::to_string(joints.size()) + " joints exceed the " +
                std::to_string(max_samples) + " samples accepted");
  }
  const int frames = static_cast<int>(frames_real);

  Take take;
  take.source = path;
  take.format = TakeFormat::kGltf;
  take.fps = fps;
  take.frame_count = frames;
  const std::size_t jn = joints.size();
  take.skeleton.joints.resize(jn);
  std::set<std::string> used_names;
  for (std::size_t j = 0; j < jn; ++j) {
    const int node = joints[j];
    Joint& joint = take.skeleton.joints[j];
    joint.name = model.nodes[static_cast<std::size_t>(node)].name;
    if (joint.name.empty()) joint.name = "node" + std::to_string(node);
    if (!used_names.insert(joint.name).second) joint.name += "_" + std::to_string(node);
    used_names.insert(joint.name);
    int p = parent[static_cast<std::size_t>(node)];
    while (p >= 0 && joint_of[static_cast<std::size_t>(p)] < 0)
      p = parent[static_cast<std::size_t>(p)];
    joint.parent = p >= 0 ? joint_of[static_cast<std::size_t>(p)] : -1;
    bool has_t = false, has_r = false;
    for (const Track* t : tracks_of[static_cast<std::size_t>(node)]) {
      has_t |= t->property != Property::kRotation;
      has_r |= t->property == Property::kRotation;
    }
    if (has_t)
      joint.channels.insert(joint.channels.end(),
                            {Channel::kXposition, Channel::kYposition, Channel::kZposition});
    if (has_r)
      joint.channels.insert(joint.channels.end(),
                            {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation});
  }

  // World transforms of the relevant nodes, then joint-relative locals.
  bool non_uniform = false;
  std::vector<Trs> world(static_cast<std::size_t>(node_count));
  std::vector<Eigen::Vector3d> joint_position(jn);
  std::vector<Eigen::Quaterniond> joint_rotation(jn);
  const auto evaluate = [&](const double* time, std::vector<LocalTransform>& out) {
    for (int n : relevant) {
      Trs local = rest[static_cast<std::size_t>(n)];
      if (time != nullptr) {
        for (const Track* t : tracks_of[static_cast<std::size_t>(n)]) t->apply(*time, local);
      }
      const int p = parent[static_cast<std::size_t>(n)];
      if (p >= 0 && !uniform(world[static_cast<std::size_t>(p)].s)) non_uniform = true;
      world[static_cast<std::size_t>(n)] =
          p >= 0 ? compose(world[static_cast<std::size_t>(p)], local) : local;
    }
    for (std::size_t j = 0; j < jn; ++j) {
      const Trs& w = world[static_cast<std::size_t>(joints[j])];
      joint_position[j] = w.t;
      joint_rotation[j] = w.r;
    }
    local_from_world(take.skeleton, joint_position.data(), joint_rotation.data(), out.data());
  };
  std::vector<LocalTransform> pose(jn);
  evaluate(nullptr, pose);
  for (std::size_t j = 0; j < jn; ++j) {
    take.skeleton.joints[j].rest_translation = pose[j].translation;
    take.skeleton.joints[j].rest_rotation = pose[j].rotation;
  }
  take.local.resize(jn * static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const double time = t0 + f / fps;
    evaluate(&time, pose);
    std::copy(pose.begin(), pose.end(),
              take.local.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(f) * jn));
  }

  char span[96];
  std::snprintf(span, sizeof span, "keys %.4g..%.4g s resampled at %g fps", t0, t1, fps);
  // Every animation with its length, from its samplers' input accessors' min/max (the spec
  // requires them on animation inputs; an animation without them lists 0 s).
  for (std::size_t a = 0; a < model.animations.size(); ++a) {
    TakeAnimation entry;
    entry.name =
        model.animations[a].name.empty() ? "#" + std::to_string(a) : model.animations[a].name;
    entry.selected = a == which;
    double first = INFINITY, last = -INFINITY;
    for (const tinygltf::AnimationSampler& sampler : model.animations[a].samplers) {
      if (sampler.input < 0 || static_cast<std::size_t>(sampler.input) >= model.accessors.size())
        continue;
      const tinygltf::Accessor& input = model.accessors[static_cast<std::size_t>(sampler.input)];
      if (input.minValues.size() == 1 && input.maxValues.size() == 1) {
        first = std::min(first, input.minValues[0]);
        last = std::max(last, input.maxValues[0]);
      }
    }
    entry.duration_s = std::isfinite(last - first) && last > first ? last - first : 0.0;
    take.animations.push_back(std::move(entry));
  }
  take.notes.push_back("glTF: " + anim_label + " (" + std::to_string(which + 1) + " of " +
                       std::to_string(model.animations.size()) + "), " + std::to_string(jn) +
                       " joints from " + source + ", " + span);
  bool cubic = false;
  for (const Track& t : tracks) cubic |= t.interpolation == Interpolation::kCubic;
  if (cubic)
    take.notes.push_back("CUBICSPLINE channels sampled from their key values (tangents ignored)");
  if (non_uniform)
    take.notes.push_back(
        "non-uniform node scale: child offsets scaled per axis (approximate under rotation)");
  validate_take(take);
  return take;
}

Take load_gltf(const std::string& path, const std::string& animation, double fps) {
  return parse_gltf(read_file_bytes(path), path, animation, fps);
}

}  // namespace labanseg
