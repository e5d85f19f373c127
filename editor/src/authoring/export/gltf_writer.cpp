// glTF 2.0 / GLB writer on tinygltf 2.7 (Debian's shared library; its implementation is not
// compiled here). Layout of the file it writes (docs/export.md):
//   nodes 0..J-1   the take's joints, same order and names, rest pose as TRS;
//   node  J        "armature": parent of every root joint, identity (the skin's common root);
//   node  J+1      "bone_shapes": the skinned mesh, a scene root without transform (glTF
//                  ignores a skinned mesh node's transforms; the validator warns otherwise);
//   one buffer (the GLB BIN chunk), one buffer view per accessor, every view 4-byte aligned;
//   mesh 0: one TRIANGLES primitive, POSITION (with min/max), NORMAL (flat, unit), JOINTS_0
//          (u8 or u16), WEIGHTS_0 (1, 0, 0, 0), no indices;
//   skin 0: every joint node, inverse bind matrices of the rest pose, skeleton = armature;
//   one animation per clip: one shared time accessor (k / fps seconds, min/max declared),
//          one LINEAR sampler per channel.
#include "labanseg/authoring/export/gltf_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>
#include <sstream>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

namespace {

constexpr int kExportFormatVersion = 1;
constexpr std::size_t kMaxBufferBytes = std::size_t(1) << 30;  // GLB lengths are 32-bit
constexpr double kMinBoneLength = 1e-3;                        // metres; shorter links get no shape
constexpr double kMovingTranslation = 1e-6;   // metres; joints that move more get a channel
constexpr double kOctahedronWaist = 0.1;      // where the widest ring sits, fraction of length
constexpr double kOctahedronWidth = 0.1;      // ring radius, fraction of length
constexpr double kOctahedronMaxWidth = 0.04;  // metres
constexpr double kJointMarkerLength = 0.05;   // metres, for a skeleton without any bone

std::string describe(const ExportClip& clip) {
  std::string text = "clip '" + clip.name + "' (";
  if (clip.segment_id != 0) text += "segment " + std::to_string(clip.segment_id) + ", ";
  return text + "frames " + std::to_string(clip.start_frame) + "-" +
         std::to_string(clip.end_frame) + ")";
}

bool has_control_character(const std::string& name) {
  return std::any_of(name.begin(), name.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

// The float as the shortest decimal that reads back as it, as a double (0.1f -> 0.1), so
// extras show 0.1 rather than 0.10000000149011612.
double decimal(float value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  *result.ptr = '\0';
  return std::strtod(text, nullptr);
}

std::string base_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// Rest-pose world transforms (parents precede children).
struct RestPose {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> rotation;
};

RestPose rest_pose(const Skeleton& skeleton) {
  RestPose rest;
  const std::size_t n = skeleton.joints.size();
  rest.position.resize(n);
  rest.rotation.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const Eigen::Quaterniond local = joint.rest_rotation.normalized();
    if (joint.parent < 0) {
      rest.position[j] = joint.rest_translation;
      rest.rotation[j] = local;
    } else {
      const auto p = static_cast<std::size_t>(joint.parent);
      rest.position[j] = rest.position[p] + rest.rotation[p] * joint.rest_translation;
      rest.rotation[j] = (rest.rotation[p] * local).normalized();
    }
  }
  return rest;
}

// Appends typed data to the one buffer and returns the accessor over it (own buffer view).
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {
    if (model_.buffers.empty()) model_.buffers.emplace_back();
  }

  int add(const void* data, std::size_t bytes, std::size_t count, int component_type, int type,
          int target) {
    std::vector<unsigned char>& buffer = model_.buffers[0].data;
    if (buffer.size() + bytes + 4 > kMaxBufferBytes) {
      throw InputError::in_file("export", "the .glb would exceed " +
                                              std::to_string(kMaxBufferBytes >> 20) +
                                              " MiB: export fewer or shorter clips");
    }
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    buffer.resize(buffer.size() + bytes);
    std::memcpy(buffer.data() + view.byteOffset, data, bytes);
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);  // keep every view 4-byte aligned
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size()) - 1;
    accessor.byteOffset = 0;
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = count;
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  // Float elements of `components` each; with `bounds`, declares per-component min/max of
  // exactly the stored float values (the validator compares them bit for bit).
  int add_floats(const std::vector<float>& values, int components, int type, int target,
                 bool bounds) {
    const std::size_t count = values.size() / static_cast<std::size_t>(components);
    const int a = add(values.data(), values.size() * sizeof(float), count,
                      TINYGLTF_COMPONENT_TYPE_FLOAT, type, target);
    if (bounds && count > 0) {
      std::vector<double> lo(static_cast<std::size_t>(components), INFINITY);
      std::vector<double> hi(static_cast<std::size_t>(components), -INFINITY);
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t c = i % static_cast<std::size_t>(components);
        lo[c] = std::min(lo[c], static_cast<double>(values[i]));
        hi[c] = std::max(hi[c], static_cast<double>(values[i]));
      }
      model_.accessors[static_cast<std::size_t>(a)].minValues = lo;
      model_.accessors[static_cast<std::size_t>(a)].maxValues = hi;
    }
    return a;
  }

 private:
  tinygltf::Model& model_;
};

// Flat-shaded geometry fully weighted to one joint per shape.
struct BoneShapes {
  std::vector<float> position, normal, weight;  // 3, 3, 4 per vertex
  std::vector<std::uint16_t> joint;             // 4 per vertex
};

void add_triangle(BoneShapes& shapes, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c, int joint) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  for (const Eigen::Vector3d* v : {&a, &b, &c}) {
    for (int k = 0; k < 3; ++k) {
      shapes.position.push_back(static_cast<float>((*v)[k]));
      shapes.normal.push_back(static_cast<float>(n[k]));
    }
    shapes.joint.insert(shapes.joint.end(), {static_cast<std::uint16_t>(joint), 0, 0, 0});
    shapes.weight.insert(shapes.weight.end(), {1.f, 0.f, 0.f, 0.f});
  }
}

// An octahedron from `head` to `tail` (Blender's bone shape), outward-facing triangles.
void add_octahedron(BoneShapes& shapes, const Eigen::Vector3d& head, const Eigen::Vector3d& tail,
                    int joint) {
  const Eigen::Vector3d axis = tail - head;
  const double length = axis.norm();
  const Eigen::Vector3d d = axis / length;
  // u, v, d right-handed; u from the world axis least aligned with the bone.
  Eigen::Vector3d helper = Eigen::Vector3d::UnitX();
  if (std::abs(d.y()) < std::abs(d.dot(helper))) helper = Eigen::Vector3d::UnitY();
  if (std::abs(d.z()) < std::abs(d.dot(helper))) helper = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = d.cross(helper).normalized();
  const Eigen::Vector3d v = d.cross(u);
  const double width = std::min(kOctahedronWidth * length, kOctahedronMaxWidth);
  const Eigen::Vector3d waist = head + kOctahedronWaist * length * d;
  const Eigen::Vector3d ring[4] = {waist + width * u, waist + width * v, waist - width * u,
                                   waist - width * v};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& r0 = ring[i];
    const Eigen::Vector3d& r1 = ring[(i + 1) % 4];
    add_triangle(shapes, head, r1, r0, joint);
    add_triangle(shapes, tail, r0, r1, joint);
  }
}

// One octahedron per parent -> child link of at least kMinBoneLength, weighted to the
// parent; a skeleton with no such link gets a small upright marker on every joint.
BoneShapes make_bone_shapes(const Skeleton& skeleton, const RestPose& rest) {
  BoneShapes shapes;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) continue;
    const Eigen::Vector3d& head = rest.position[static_cast<std::size_t>(parent)];
    const Eigen::Vector3d& tail = rest.position[j];
    if ((tail - head).norm() >= kMinBoneLength) add_octahedron(shapes, head, tail, parent);
  }
  if (shapes.position.empty()) {
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      add_octahedron(shapes, rest.position[j],
                     rest.position[j] + kJointMarkerLength * Eigen::Vector3d::UnitY(),
                     static_cast<int>(j));
    }
  }
  return shapes;
}

void add_mesh_and_skin(tinygltf::Model& model, BufferBuilder& buffers, const Skeleton& skeleton,
                       const RestPose& rest, int armature_node, int mesh_node) {
  const BoneShapes shapes = make_bone_shapes(skeleton, rest);
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = buffers.add_floats(shapes.position, 3, TINYGLTF_TYPE_VEC3,
                                                        TINYGLTF_TARGET_ARRAY_BUFFER, true);
  primitive.attributes["NORMAL"] =
      buffers.add_floats(shapes.normal, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  const std::size_t vertices = shapes.position.size() / 3;
  if (skeleton.joint_count() <= 256) {
    std::vector<std::uint8_t> joints(shapes.joint.begin(), shapes.joint.end());
    primitive.attributes["JOINTS_0"] =
        buffers.add(joints.data(), joints.size(), vertices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                    TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  } else {
    primitive.attributes["JOINTS_0"] = buffers.add(
        shapes.joint.data(), shapes.joint.size() * sizeof(std::uint16_t), vertices,
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  primitive.attributes["WEIGHTS_0"] =
      buffers.add_floats(shapes.weight, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  tinygltf::Mesh mesh;
  mesh.name = "bone_shapes";
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);

  // Inverse bind matrices: inverse rest-pose world transforms, column-major.
  std::vector<float> matrices;
  matrices.reserve(skeleton.joints.size() * 16);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    Eigen::Affine3d world = Eigen::Affine3d::Identity();
    world.translate(rest.position[j]);
    world.rotate(rest.rotation[j]);
    Eigen::Matrix4d inverse = world.inverse(Eigen::Isometry).matrix();
    inverse.row(3) << 0.0, 0.0, 0.0, 1.0;
    for (int column = 0; column < 4; ++column) {
      for (int row = 0; row < 4; ++row)
        matrices.push_back(static_cast<float>(inverse(row, column)));
    }
  }
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.inverseBindMatrices = buffers.add_floats(matrices, 16, TINYGLTF_TYPE_MAT4, 0, false);
  skin.skeleton = armature_node;
  skin.joints.resize(skeleton.joints.size());
  std::iota(skin.joints.begin(), skin.joints.end(), 0);
  model.skins.push_back(skin);

  tinygltf::Node& node = model.nodes[static_cast<std::size_t>(mesh_node)];
  node.mesh = 0;
  node.skin = 0;
}

// The local transform exported for `joint` at native `frame`: the take's, or in a gap the
// last one before it that is present (`held`, updated here).
const LocalTransform& exported_local(const Take& take, int frame, int joint, LocalTransform& held) {
  const LocalTransform& l = take.local_at(frame, joint);
  if (take.is_present(frame, joint) && l.translation.allFinite() &&
      l.rotation.coeffs().allFinite()) {
    held = l;
  }
  return held;
}

// What a joint holds before `first` for the gap rule: its last present sample, else its rest.
LocalTransform held_before(const Take& take, int first, int joint) {
  const Joint& j = take.skeleton.joints[static_cast<std::size_t>(joint)];
  LocalTransform held{j.rest_translation, j.rest_rotation.normalized()};
  if (take.present.empty()) return held;
  for (int f = first - 1; f >= 0; --f) {
    if (take.is_present(f, joint)) return take.local_at(f, joint);
  }
  return held;
}

nlohmann::json clip_extras(const Take& take, const ExportClip& clip) {
  nlohmann::json j;
  j["source_take"] = base_name(take.source);
  j["source_fps"] = take.fps;
  j["source_frames"] = {clip.start_frame, clip.end_frame};
  j["source_seconds"] = {(clip.start_frame - 1) / take.fps, (clip.end_frame - 1) / take.fps};
  j["segment_id"] = clip.segment_id;
  j["limb"] = clip.limb;
  j["confidence"] = clip.confidence;
  if (clip.type >= 0) {
    j["type"] = clip.type;
    j["variation"] = clip.variation;
  }
  if (clip.has_effort) {
    for (int f = 0; f < kEffortFactorCount; ++f) {
      const auto factor = static_cast<EffortFactor>(f);
      const float* o = &clip.effort[static_cast<std::size_t>(f * kEffortElementCount)];
      j["effort"][effort_factor_name(factor)] = {decimal(o[0]), decimal(o[1]), decimal(o[2])};
      // The winning element: the largest of the three outputs (as the segments file says).
      const int best = static_cast<int>(std::max_element(o, o + kEffortElementCount) - o);
      j["elements"][effort_factor_name(factor)] = effort_element_name(factor, best);
    }
  }
  return nlohmann::json{{"labanseg", j}};
}

void add_animation(tinygltf::Model& model, BufferBuilder& buffers, const Take& take,
                   const ExportClip& clip) {
  const int first = clip.start_frame - 1;  // 0-based native frames
  const int count = clip.end_frame - clip.start_frame + 1;
  const int n = take.skeleton.joint_count();

  std::vector<float> times(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    times[static_cast<std::size_t>(k)] = static_cast<float>(k / take.fps);
    if (k > 0 && !(times[static_cast<std::size_t>(k)] > times[static_cast<std::size_t>(k - 1)])) {
      throw InputError::in_file("export", describe(clip) + " is too long for 32-bit key times at " +
                                              std::to_string(take.fps) + " fps");
    }
  }
  tinygltf::Animation animation;
  animation.name = clip.name;
  const int time_accessor = buffers.add_floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, /*bounds=*/true);

  const auto add_channel = [&](int joint, const char* path, const std::vector<float>& values,
                               int components) {
    tinygltf::AnimationSampler sampler;
    sampler.input = time_accessor;
    sampler.output = buffers.add_floats(
        values, components, components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 0, false);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = joint;
    channel.target_path = path;
    animation.channels.push_back(channel);
  };

  std::vector<float> rotation(static_cast<std::size_t>(count) * 4);
  std::vector<float> translation(static_cast<std::size_t>(count) * 3);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = take.skeleton.joints[static_cast<std::size_t>(j)];
    LocalTransform held = held_before(take, first, j);
    Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
    double moved = 0.0;
    for (int k = 0; k < count; ++k) {
      const LocalTransform& l = exported_local(take, first + k, j, held);
      Eigen::Quaterniond q = l.rotation.normalized();
      // Sign-continuous: each key on the same side as the previous one (the first with w >= 0),
      // so LINEAR interpolation takes the short way.
      if ((k == 0 && q.w() < 0.0) || (k > 0 && q.dot(previous) < 0.0)) q.coeffs() = -q.coeffs();
      previous = q;
      float* r = &rotation[static_cast<std::size_t>(k) * 4];
      r[0] = static_cast<float>(q.x());
      r[1] = static_cast<float>(q.y());
      r[2] = static_cast<float>(q.z());
      r[3] = static_cast<float>(q.w());
      float* t = &translation[static_cast<std::size_t>(k) * 3];
      for (int c = 0; c < 3; ++c) t[c] = static_cast<float>(l.translation[c]);
      moved = std::max(moved, (l.translation - joint.rest_translation).cwiseAbs().maxCoeff());
    }
    if (joint.parent < 0 || moved > kMovingTranslation)
      add_channel(j, "translation", translation, 3);
    add_channel(j, "rotation", rotation, 4);
  }
  model.animations.push_back(std::move(animation));
}

// GLB bytes with their JSON chunk edited by `edit` (header and chunk lengths rewritten, the
// JSON padded with spaces to 4 bytes, the BIN chunk kept as it is).
std::string with_extras(const std::string& glb, const std::function<void(nlohmann::json&)>& edit) {
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, glb.data() + at, 4);  // GLB is little-endian, as is every target here
    return v;
  };
  if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0 || u32(16) != 0x4E4F534Au ||
      20 + std::size_t(u32(12)) > glb.size()) {
    throw InputError::in_file("export", "tinygltf wrote an unexpected GLB layout");
  }
  const std::size_t json_length = u32(12);
  nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
  edit(gltf);
  std::string text = gltf.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  const std::string bin = glb.substr(20 + json_length);
  const std::size_t total = 20 + text.size() + bin.size();
  if (total > kMaxBufferBytes + (std::size_t(64) << 20)) {
    throw InputError::in_file("export", "the .glb would be too large");
  }
  std::string out(20, '\0');
  const auto put = [&](std::size_t at, std::uint32_t v) { std::memcpy(&out[at], &v, 4); };
  std::memcpy(&out[0], "glTF", 4);
  put(4, 2);
  put(8, static_cast<std::uint32_t>(total));
  put(12, static_cast<std::uint32_t>(text.size()));
  put(16, 0x4E4F534Au);
  return out + text + bin;
}

}  // namespace

void validate_export_clips(const Take& take, const std::vector<ExportClip>& clips,
                           const std::string& source) {
  if (clips.empty()) throw InputError::in_file(source, "no clip to export");
  std::map<std::string, std::size_t> names;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const ExportClip& clip = clips[c];
    if (clip.name.empty()) throw InputError::in_file(source, describe(clip) + " has an empty name");
    if (has_control_character(clip.name)) {
      throw InputError::in_file(source, describe(clip) + ": the name has a control character");
    }
    const auto [it, inserted] = names.emplace(clip.name, c);
    if (!inserted) {
      throw InputError::in_file(
          source, describe(clips[it->second]) + " and " + describe(clip) + " have the same name");
    }
    if (clip.start_frame < 1) {
      throw InputError::in_file(source, describe(clip) + " starts before the take's first frame 1");
    }
    if (clip.end_frame > take.frame_count) {
      throw InputError::in_file(source, describe(clip) + " ends after the take's last frame " +
                                            std::to_string(take.frame_count));
    }
    if (clip.end_frame <= clip.start_frame) {
      throw InputError::in_file(
          source, describe(clip) + " has zero length: a clip must end after it starts");
    }
  }
  // Overlaps: in start order, each clip against the one reaching furthest before it. Sharing
  // the one boundary frame (end of one == start of the next) is allowed.
  std::vector<std::size_t> order(clips.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return clips[a].start_frame < clips[b].start_frame;
  });
  std::size_t furthest = order[0];
  for (std::size_t i = 1; i < order.size(); ++i) {
    const ExportClip& clip = clips[order[i]];
    if (clip.start_frame < clips[furthest].end_frame) {
      throw InputError::in_file(source, describe(clips[furthest]) + " and " + describe(clip) +
                                            " overlap (clips may share only a boundary frame)");
    }
    if (clip.end_frame > clips[furthest].end_frame) furthest = order[i];
  }
}

std::string build_glb(const Take& take, const std::vector<ExportClip>& clips,
                      const StateMachine& machine) {
  validate_export_clips(take, clips, "export");
  validate_state_machine(machine, static_cast<int>(clips.size()), "export: state machine");
  const Skeleton& skeleton = take.skeleton;
  const int n = skeleton.joint_count();
  // Refuse early what could not fit in a GLB (32-bit lengths) before allocating it.
  std::uint64_t keys = 0;
  for (const ExportClip& clip : clips)
    keys += static_cast<std::uint64_t>(clip.end_frame - clip.start_frame + 1);
  if (keys * static_cast<std::uint64_t>(n) * 28u > kMaxBufferBytes) {
    throw InputError::in_file("export", "the .glb would exceed " +
                                            std::to_string(kMaxBufferBytes >> 20) +
                                            " MiB: export fewer or shorter clips");
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "labanseg export";
  const RestPose rest = rest_pose(skeleton);

  model.nodes.resize(static_cast<std::size_t>(n) + 2);
  const int armature_node = n;
  const int mesh_node = n + 1;
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    tinygltf::Node& node = model.nodes[static_cast<std::size_t>(j)];
    node.name = joint.name;
    const Eigen::Vector3d& t = joint.rest_translation;
    if (!t.isZero(0.0)) node.translation = {t.x(), t.y(), t.z()};
    const Eigen::Quaterniond r = joint.rest_rotation.normalized();
    if (!r.isApprox(Eigen::Quaterniond::Identity(), 0.0))
      node.rotation = {r.x(), r.y(), r.z(), r.w()};
    const int parent = joint.parent < 0 ? armature_node : joint.parent;
    model.nodes[static_cast<std::size_t>(parent)].children.push_back(j);
  }
  model.nodes[static_cast<std::size_t>(armature_node)].name = "armature";
  model.nodes[static_cast<std::size_t>(mesh_node)].name = "bone_shapes";

  BufferBuilder buffers(model);
  add_mesh_and_skin(model, buffers, skeleton, rest, armature_node, mesh_node);
  for (const ExportClip& clip : clips) add_animation(model, buffers, take, clip);

  tinygltf::Scene scene;
  scene.name = std::filesystem::path(take.source).stem().string();
  scene.nodes = {armature_node, mesh_node};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true)) {
    throw InputError::in_file("export", "tinygltf could not serialise the model");
  }
  // Extras go in after serialisation: tinygltf 2.7 writes an empty array or object inside a
  // Value as null (a machine without transitions would lose its "transitions": []).
  return with_extras(out.str(), [&](nlohmann::json& gltf) {
    for (std::size_t c = 0; c < clips.size(); ++c) {
      gltf["animations"][c]["extras"] = clip_extras(take, clips[c]);
    }
    gltf["scenes"][0]["extras"] = {
        {"labanseg",
         {{"format", "labanseg-export"},
          {"version", kExportFormatVersion},
          {"source_take", base_name(take.source)},
          {"source_fps", take.fps},
          {"source_frame_count", take.frame_count},
          {"state_machine", nlohmann::json::parse(state_machine_to_json(machine))}}}};
  });
}

void write_glb(const std::string& path, const Take& take, const std::vector<ExportClip>& clips,
               const StateMachine& machine) {
  write_file_atomically(path, build_glb(take, clips, machine));
}

}  // namespace labanseg
