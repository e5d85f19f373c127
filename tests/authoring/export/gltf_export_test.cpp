// glTF export: the .glb read back with tinygltf, animations sampled (LINEAR, slerp) at every
// source frame of every clip, and joint world positions from forward kinematics on the glTF
// nodes compared with the take's own forward kinematics (within 1e-4 m) — on the synthetic
// sample take (clips = its true spans), the real CMU 86_01 take (ASF/AMC) and a PERFORM
// Effort clip (BVH). Also: the skin's bind pose, quaternion keys (unit, sign-continuous),
// the extras schema (docs/export.md), the selection/naming rules of `labanseg export`, and
// bad input refused with a one-line error and nothing written.
#include "labanseg/authoring/export/gltf_writer.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "expect_input_error.h"
#include "test_data.h"

using namespace labanseg;
using labanseg::test::expect_input_error;

namespace {

// ---- Reading the export back -------------------------------------------------------------

tinygltf::Model parse_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool ok = loader.LoadBinaryFromMemory(&model, &error, &warning,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()));
  INFO(error << warning);
  REQUIRE(ok);
  return model;
}

// Float elements of an accessor (tightly packed float data, as the writer makes it).
std::vector<float> floats(const tinygltf::Model& m, int accessor_index) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor_index)];
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  std::vector<float> out(a.count * static_cast<std::size_t>(components));
  REQUIRE(v.byteOffset + a.byteOffset + out.size() * sizeof(float) <=
          m.buffers[static_cast<std::size_t>(v.buffer)].data.size());
  std::memcpy(
      out.data(),
      m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset,
      out.size() * sizeof(float));
  return out;
}

struct Trs {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
};

Trs node_rest(const tinygltf::Node& node) {
  Trs trs;
  if (node.translation.size() == 3)
    trs.t = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4) {
    trs.r =
        Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
  }
  REQUIRE(node.scale.empty());
  REQUIRE(node.matrix.empty());
  return trs;
}

// Node TRS at `time` seconds: rest values overridden by the animation's LINEAR channels
// (translation lerped, rotation slerped, clamped at both ends).
std::vector<Trs> sample_nodes(const tinygltf::Model& m, const tinygltf::Animation& anim,
                              double time) {
  std::vector<Trs> nodes;
  for (const tinygltf::Node& node : m.nodes) nodes.push_back(node_rest(node));
  for (const tinygltf::AnimationChannel& channel : anim.channels) {
    const tinygltf::AnimationSampler& sampler =
        anim.samplers[static_cast<std::size_t>(channel.sampler)];
    REQUIRE(sampler.interpolation == "LINEAR");
    const std::vector<float> times = floats(m, sampler.input);
    const std::vector<float> values = floats(m, sampler.output);
    std::size_t i = 0;
    double alpha = 0.0;
    if (time >= times.back()) {
      i = times.size() - 1;
    } else if (time > times.front()) {
      i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) -
                                   times.begin()) -
          1;
      alpha = (time - times[i]) / (times[i + 1] - times[i]);
    }
    const std::size_t next = std::min(i + 1, times.size() - 1);
    Trs& trs = nodes[static_cast<std::size_t>(channel.target_node)];
    if (channel.target_path == "translation") {
      const Eigen::Vector3d a(values[i * 3], values[i * 3 + 1], values[i * 3 + 2]);
      const Eigen::Vector3d b(values[next * 3], values[next * 3 + 1], values[next * 3 + 2]);
      trs.t = a + alpha * (b - a);
    } else {
      REQUIRE(channel.target_path == "rotation");
      const Eigen::Quaterniond a(values[i * 4 + 3], values[i * 4], values[i * 4 + 1],
                                 values[i * 4 + 2]);
      const Eigen::Quaterniond b(values[next * 4 + 3], values[next * 4], values[next * 4 + 1],
                                 values[next * 4 + 2]);
      trs.r = a.normalized().slerp(alpha, b.normalized());
    }
  }
  return nodes;
}

// World positions of every node from the scene roots down.
std::vector<Eigen::Vector3d> node_world_positions(const tinygltf::Model& m,
                                                  const std::vector<Trs>& local) {
  std::vector<Eigen::Vector3d> position(m.nodes.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> rotation(m.nodes.size(), Eigen::Quaterniond::Identity());
  std::vector<int> stack(m.scenes[0].nodes.begin(), m.scenes[0].nodes.end());
  std::vector<int> parent(m.nodes.size(), -1);
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    for (int c : m.nodes[n].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(n);
  }
  while (!stack.empty()) {
    const auto n = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    const Trs& l = local[n];
    if (parent[n] < 0) {
      position[n] = l.t;
      rotation[n] = l.r;
    } else {
      const auto p = static_cast<std::size_t>(parent[n]);
      position[n] = position[p] + rotation[p] * l.t;
      rotation[n] = rotation[p] * l.r;
    }
    for (int c : m.nodes[n].children) stack.push_back(c);
  }
  return position;
}

// Largest distance (metres) between the take's joint positions and the glTF joints' over every
// source frame of every clip; checks the structure along the way.
double round_trip_error(const Take& take, const std::vector<ExportClip>& clips,
                        const tinygltf::Model& m) {
  const int n = take.skeleton.joint_count();
  REQUIRE(m.skins.size() == 1);
  REQUIRE(m.skins[0].joints.size() == static_cast<std::size_t>(n));
  REQUIRE(m.animations.size() == clips.size());
  for (int j = 0; j < n; ++j) {
    const int node = m.skins[0].joints[static_cast<std::size_t>(j)];
    CHECK(m.nodes[static_cast<std::size_t>(node)].name ==
          take.skeleton.joints[static_cast<std::size_t>(j)].name);
  }
  double worst = 0.0;
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> rotation;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const tinygltf::Animation& anim = m.animations[c];
    CHECK(anim.name == clips[c].name);
    for (int f = clips[c].start_frame - 1; f < clips[c].end_frame; ++f) {
      const double time = (f - (clips[c].start_frame - 1)) / take.fps;
      const std::vector<Eigen::Vector3d> world =
          node_world_positions(m, sample_nodes(m, anim, time));
      forward_kinematics(take, f, position, rotation);
      for (int j = 0; j < n; ++j) {
        const int node = m.skins[0].joints[static_cast<std::size_t>(j)];
        worst = std::max(
            worst,
            (world[static_cast<std::size_t>(node)] - position[static_cast<std::size_t>(j)]).norm());
      }
    }
  }
  return worst;
}

// Every rotation key is unit and on the same side as the previous key; every time accessor
// starts at 0, steps by 1/fps and declares its bounds.
void check_keys(const Take& take, const tinygltf::Model& m) {
  for (const tinygltf::Animation& anim : m.animations) {
    for (const tinygltf::AnimationChannel& channel : anim.channels) {
      const tinygltf::AnimationSampler& sampler =
          anim.samplers[static_cast<std::size_t>(channel.sampler)];
      const std::vector<float> times = floats(m, sampler.input);
      const tinygltf::Accessor& input = m.accessors[static_cast<std::size_t>(sampler.input)];
      REQUIRE(input.minValues.size() == 1);
      CHECK(input.minValues[0] == 0.0);
      CHECK(input.maxValues[0] == static_cast<double>(times.back()));
      CHECK(times.back() ==
            doctest::Approx(static_cast<double>(times.size() - 1) / take.fps).epsilon(1e-6));
      if (channel.target_path != "rotation") continue;
      const std::vector<float> q = floats(m, sampler.output);
      for (std::size_t k = 0; k < q.size() / 4; ++k) {
        const double norm = std::sqrt(q[4 * k] * q[4 * k] + q[4 * k + 1] * q[4 * k + 1] +
                                      q[4 * k + 2] * q[4 * k + 2] + q[4 * k + 3] * q[4 * k + 3]);
        REQUIRE(std::abs(norm - 1.0) < 1e-6);
        if (k == 0) continue;
        const double dot = q[4 * k] * q[4 * k - 4] + q[4 * k + 1] * q[4 * k - 3] +
                           q[4 * k + 2] * q[4 * k - 2] + q[4 * k + 3] * q[4 * k - 1];
        REQUIRE(dot >= 0.0);
      }
    }
  }
}

// The skin binds at the rest pose: world(rest) * inverse bind matrix is the identity.
void check_bind_pose(const tinygltf::Model& m) {
  const std::vector<float> ibm = floats(m, m.skins[0].inverseBindMatrices);
  std::vector<Trs> rest;
  for (const tinygltf::Node& node : m.nodes) rest.push_back(node_rest(node));
  const std::vector<Eigen::Vector3d> world = node_world_positions(m, rest);
  for (std::size_t j = 0; j < m.skins[0].joints.size(); ++j) {
    Eigen::Matrix4d inverse;
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 4; ++row)
        inverse(row, col) = ibm[j * 16 + static_cast<std::size_t>(col * 4 + row)];
    }
    // The inverse bind matrix maps the joint's rest world position to the origin.
    const Eigen::Vector4d p =
        inverse * world[static_cast<std::size_t>(m.skins[0].joints[j])].homogeneous();
    CHECK(p.head<3>().norm() < 1e-5);
    CHECK(inverse.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)));
  }
}

// ---- Inputs --------------------------------------------------------------------------------

// Known, distinct Effort outputs per segment id (test inputs; not a classifier's results).
std::array<float, 12> effort_of(int id) {
  std::array<float, 12> e{};
  for (int f = 0; f < 4; ++f) {
    const int winner = (id + f) % 3;
    for (int k = 0; k < 3; ++k)
      e[static_cast<std::size_t>(f * 3 + k)] = k == winner ? 0.75f : 0.125f;
  }
  return e;
}

std::string limb_of(const std::string& arm) {
  if (arm == "left" || arm == "right") return arm + "_arm";
  return arm;  // "both", "left_leg", "right_leg"
}

// A segments file for `take` whose segments are `spans` (native 0-based inclusive frames).
SegmentsFile segments_for(const Take& take, const std::vector<TruthSpan>& spans) {
  SegmentsFile file;
  file.take = take.source;
  file.native_fps = take.fps;
  file.native_frames = take.frame_count;
  file.method = "truth";
  int id = 1;
  for (const TruthSpan& span : spans) {
    StoredSegment s;
    s.id = id;
    s.start_frame = span.start_frame + 1;
    s.end_frame = span.end_frame + 1;
    s.start_s = span.start_frame / take.fps;
    s.end_s = span.end_frame / take.fps;
    s.segment.limb = limb_of(span.arm);
    s.segment.confidence = 0.5 + 0.01 * id;
    s.segment.has_effort = true;
    s.segment.effort = effort_of(id);
    file.segments.push_back(s);
    ++id;
  }
  return file;
}

ExportClip clip(const std::string& name, int start_frame, int end_frame) {
  ExportClip c;
  c.name = name;
  c.start_frame = start_frame;
  c.end_frame = end_frame;
  return c;
}

std::vector<std::string> clip_names(const std::vector<ExportClip>& clips) {
  std::vector<std::string> names;
  for (const ExportClip& c : clips) names.push_back(c.name);
  return names;
}

// Exports `clips` of `take`, reads them back and checks everything above; returns the error.
double export_and_check(const Take& take, const std::vector<ExportClip>& clips) {
  const std::string bytes = build_glb(take, clips, default_state_machine(clip_names(clips)));
  REQUIRE(bytes.size() > 12);
  CHECK(std::memcmp(bytes.data(), "glTF", 4) == 0);
  CHECK(bytes.size() % 4 == 0);
  const tinygltf::Model m = parse_glb(bytes);
  check_keys(take, m);
  check_bind_pose(m);
  return round_trip_error(take, clips, m);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("export of the sample take's true spans reproduces its joint positions") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const std::vector<TruthSpan> spans =
      read_truth_csv(test::source_path("assets/takes/sample.truth.csv"), take.fps);
  REQUIRE(spans.size() == 22);
  const SegmentsFile segments = segments_for(take, spans);
  std::map<int, std::string> names;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof(name), "%s_%02zu", spans[k].label.c_str(), k + 1);
    names[static_cast<int>(k + 1)] = name;
  }
  const std::vector<ExportClip> clips =
      clips_from_segments(take, segments, "sample.segments.json", ClipSelection{}, names, "names");
  REQUIRE(clips.size() == 22);
  CHECK(clips[0].name == "point_01");
  CHECK(clips[2].name == "kick_03");
  const double error = export_and_check(take, clips);
  MESSAGE("sample.bvh: 22 clips, largest joint position error " << error << " m");
  CHECK(error < 1e-4);
}

TEST_CASE("export of CMU 86_01 (ASF/AMC) clips reproduces its joint positions") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path("cmu86/86_01.amc"));
  // The punch and two kicks of 86_01.motions.csv (1-based frames 2000-2502, 3196-3496, 3522-3771).
  std::vector<TruthSpan> spans(3);
  const int frames[3][2] = {{2000, 2502}, {3196, 3496}, {3522, 3771}};
  for (int k = 0; k < 3; ++k) {
    spans[static_cast<std::size_t>(k)].start_frame = frames[k][0] - 1;
    spans[static_cast<std::size_t>(k)].end_frame = frames[k][1] - 1;
    spans[static_cast<std::size_t>(k)].arm = k == 0 ? "both" : "right_leg";
  }
  const std::vector<ExportClip> clips = clips_from_segments(
      take, segments_for(take, spans), "86_01.segments.json", ClipSelection{}, {}, "");
  CHECK(clip_names(clips) == std::vector<std::string>{"both_01", "right_leg_02", "right_leg_03"});
  const double error = export_and_check(take, clips);
  MESSAGE("86_01.amc: 3 clips, largest joint position error " << error << " m");
  CHECK(error < 1e-4);
}

TEST_CASE("export of a PERFORM Effort clip (BVH) reproduces its joint positions") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path("perform-effort/throwing_1_0_1_1.bvh"));
  std::vector<TruthSpan> spans(1);
  spans[0].start_frame = 0;
  spans[0].end_frame = take.frame_count - 1;
  spans[0].arm = "right";
  const std::vector<ExportClip> clips = clips_from_segments(
      take, segments_for(take, spans), "throwing.json", ClipSelection{}, {}, "");
  const double error = export_and_check(take, clips);
  MESSAGE("throwing_1_0_1_1.bvh: whole clip, largest joint position error " << error << " m");
  CHECK(error < 1e-4);
}

TEST_CASE("the export's node tree, skinned mesh and extras follow docs/export.md") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const std::vector<TruthSpan> spans =
      read_truth_csv(test::source_path("assets/takes/sample.truth.csv"), take.fps);
  const SegmentsFile segments = segments_for(take, spans);
  const std::vector<ExportClip> clips = clips_from_segments(
      take, segments, "s.json", parse_clip_selection("4, 2", "--accept"), {{4, "wave"}}, "names");
  REQUIRE(clips.size() == 2);
  CHECK(clips[0].name == "right_arm_02");  // take order, default name from limb and id
  CHECK(clips[1].name == "wave");
  StateMachine machine = default_state_machine(clip_names(clips));
  machine.transitions.push_back({1, 0, {ConditionKind::kEffort, "sudden"}});
  const tinygltf::Model m = parse_glb(build_glb(take, clips, machine));

  const int n = take.skeleton.joint_count();
  REQUIRE(m.nodes.size() == static_cast<std::size_t>(n) + 2);
  CHECK(m.nodes[static_cast<std::size_t>(n)].name == "armature");
  CHECK(m.scenes[0].nodes == std::vector<int>{n, n + 1});
  const tinygltf::Node& mesh_node = m.nodes[static_cast<std::size_t>(n) + 1];
  CHECK(mesh_node.skin == 0);
  CHECK(mesh_node.mesh == 0);
  CHECK(mesh_node.translation.empty());
  CHECK(m.skins[0].skeleton == n);
  // Mesh: one octahedron (8 triangles) per bone of at least 1 mm, full weight on the parent.
  const tinygltf::Primitive& primitive = m.meshes[0].primitives[0];
  for (const char* attribute : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"}) {
    CHECK(primitive.attributes.count(attribute) == 1);
  }
  int bones = 0;
  for (const Joint& joint : take.skeleton.joints)
    bones += joint.parent >= 0 && joint.rest_translation.norm() >= 1e-3;
  const tinygltf::Accessor& positions =
      m.accessors[static_cast<std::size_t>(primitive.attributes.at("POSITION"))];
  CHECK(positions.count == static_cast<std::size_t>(bones) * 24);
  CHECK(positions.minValues.size() == 3);
  const std::vector<float> normals = floats(m, primitive.attributes.at("NORMAL"));
  for (std::size_t v = 0; v < normals.size() / 3; ++v) {
    CHECK(Eigen::Vector3f(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]).norm() ==
          doctest::Approx(1.0).epsilon(1e-6));
  }
  const std::vector<float> weights = floats(m, primitive.attributes.at("WEIGHTS_0"));
  for (std::size_t v = 0; v < weights.size() / 4; ++v) {
    CHECK(weights[4 * v] == 1.f);
    CHECK(weights[4 * v + 1] + weights[4 * v + 2] + weights[4 * v + 3] == 0.f);
  }

  // Per-animation extras.
  const tinygltf::Value& extras = m.animations[1].extras.Get("labanseg");
  REQUIRE(extras.IsObject());
  CHECK(extras.Get("source_take").Get<std::string>() == "sample.bvh");
  CHECK(extras.Get("segment_id").GetNumberAsInt() == 4);
  CHECK(extras.Get("source_frames").Get(0).GetNumberAsInt() == spans[3].start_frame + 1);
  CHECK(extras.Get("source_frames").Get(1).GetNumberAsInt() == spans[3].end_frame + 1);
  CHECK(extras.Get("source_seconds").Get(0).GetNumberAsDouble() ==
        doctest::Approx(spans[3].start_frame / 30.0));
  CHECK(extras.Get("limb").Get<std::string>() == "right_arm");
  CHECK(extras.Get("confidence").GetNumberAsDouble() == doctest::Approx(0.54));
  // effort_of(4): winners (4+f)%3 = 1, 2, 0, 1 -> neutral, sudden, light, neutral.
  CHECK(extras.Get("effort").Get("space").Get(1).GetNumberAsDouble() == 0.75);
  CHECK(extras.Get("effort").Get("space").Get(0).GetNumberAsDouble() == 0.125);
  CHECK(extras.Get("elements").Get("space").Get<std::string>() == "neutral");
  CHECK(extras.Get("elements").Get("time").Get<std::string>() == "sudden");
  CHECK(extras.Get("elements").Get("weight").Get<std::string>() == "light");
  CHECK(extras.Get("elements").Get("flow").Get<std::string>() == "neutral");

  // Scene extras: the state machine, readable by state_machine_from_json.
  const tinygltf::Value& scene = m.scenes[0].extras.Get("labanseg");
  CHECK(scene.Get("format").Get<std::string>() == "labanseg-export");
  CHECK(scene.Get("source_frame_count").GetNumberAsInt() == take.frame_count);
  const tinygltf::Value& sm = scene.Get("state_machine");
  REQUIRE(sm.IsObject());
  CHECK(sm.Get("initial").Get<std::string>() == "right_arm_02");
  REQUIRE(sm.Get("transitions").ArrayLen() == 2);
  CHECK(sm.Get("transitions").Get(1).Get("condition").Get("kind").Get<std::string>() == "effort");
  CHECK(sm.Get("transitions").Get(1).Get("condition").Get("value").Get<std::string>() == "sudden");
  CHECK(sm.Get("states").Get(1).Get("clip").GetNumberAsInt() == 1);
}

TEST_CASE("a joint whose translation moves gets a translation channel; gaps hold the last sample") {
  // Two joints: a root that travels, a child that slides along its bone on frames 2-3 and is
  // missing (unfilled gap) on frame 4.
  Take take;
  take.source = "synthetic.bvh";
  take.fps = 10.0;
  take.frame_count = 5;
  take.skeleton.joints.resize(2);
  take.skeleton.joints[0].name = "root";
  take.skeleton.joints[1].name = "child";
  take.skeleton.joints[1].parent = 0;
  take.skeleton.joints[1].rest_translation = {0.0, 0.5, 0.0};
  take.local.resize(10);
  take.present.assign(10, 1);
  for (int f = 0; f < 5; ++f) {
    take.local_at(f, 0).translation = {0.1 * f, 1.0, 0.0};
    take.local_at(f, 0).rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * f, Eigen::Vector3d::UnitY()));
    take.local_at(f, 1).translation = {0.0, 0.5 + (f == 2 || f == 3 ? 0.1 * f : 0.0), 0.0};
  }
  take.present[4 * 2 + 1] = 0;
  take.local_at(4, 1).translation = {NAN, NAN, NAN};
  validate_take(take);
  const std::vector<ExportClip> clips = {clip("all", 1, 5)};
  const tinygltf::Model m = parse_glb(build_glb(take, clips, default_state_machine({"all"})));
  int translations = 0;
  for (const tinygltf::AnimationChannel& c : m.animations[0].channels)
    translations += c.target_path == "translation";
  CHECK(translations == 2);
  // Frame 5 (time 0.4 s): the child holds frame 4's translation (0.8 m along the root's Y).
  const std::vector<Eigen::Vector3d> world =
      node_world_positions(m, sample_nodes(m, m.animations[0], 0.4));
  CHECK((world[1] - Eigen::Vector3d(0.4, 1.8, 0.0)).norm() < 1e-6);
  // Frame 3 (time 0.2 s) matches the take.
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> r;
  forward_kinematics(take, 2, p, r);
  CHECK((node_world_positions(m, sample_nodes(m, m.animations[0], 0.2))[1] - p[1]).norm() < 1e-6);
}

TEST_CASE("rotation keys flip sign to stay continuous") {
  // A joint turning past 180 degrees: the take's quaternions change sign (w crosses 0 with
  // Eigen's AngleAxis below pi, and we negate every other frame on purpose); the export must
  // keep consecutive keys on the same side.
  Take take;
  take.source = "spin.bvh";
  take.fps = 30.0;
  take.frame_count = 40;
  take.skeleton.joints.resize(2);
  take.skeleton.joints[0].name = "root";
  take.skeleton.joints[1].name = "tip";
  take.skeleton.joints[1].parent = 0;
  take.skeleton.joints[1].rest_translation = {1.0, 0.0, 0.0};
  take.local.resize(80);
  for (int f = 0; f < 40; ++f) {
    Eigen::Quaterniond q(Eigen::AngleAxisd(0.2 * f, Eigen::Vector3d::UnitY()));
    if (f % 2 == 1) q.coeffs() = -q.coeffs();
    take.local_at(f, 0).rotation = q;
    take.local_at(f, 1).translation = {1.0, 0.0, 0.0};
  }
  const std::vector<ExportClip> clips = {clip("spin", 1, 40)};
  const tinygltf::Model m = parse_glb(build_glb(take, clips, default_state_machine({"spin"})));
  check_keys(take, m);
  CHECK(round_trip_error(take, clips, m) < 1e-5);
  // One clip: the machine has no transition, stored as an empty array (not null). Read from
  // the JSON chunk itself: tinygltf 2.7 turns an empty array in extras into null when reading.
  const std::string bytes = build_glb(take, clips, default_state_machine({"spin"}));
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const nlohmann::json gltf = nlohmann::json::parse(bytes.substr(20, json_length));
  const nlohmann::json& transitions =
      gltf["scenes"][0]["extras"]["labanseg"]["state_machine"]["transitions"];
  CHECK(transitions.is_array());
  CHECK(transitions.empty());
}

TEST_CASE("export selection and names") {
  StoredSegment s;
  s.id = 3;
  s.segment.limb = "left_arm";
  CHECK(default_clip_name(s) == "left_arm_03");
  s.id = 112;
  s.segment.limb = "";
  CHECK(default_clip_name(s) == "clip_112");

  CHECK(parse_clip_selection("all", "--accept").mode == ClipSelection::Mode::kAll);
  CHECK(parse_clip_selection("non-overlapping", "--accept").mode ==
        ClipSelection::Mode::kNonOverlapping);
  const ClipSelection some = parse_clip_selection("7,3, 12", "--accept");
  CHECK(some.mode == ClipSelection::Mode::kIds);
  CHECK(some.ids == std::vector<int>{7, 3, 12});
  expect_input_error([] { parse_clip_selection("3,x", "--accept"); },
                     "--accept: 'x' is not a segment id");
  expect_input_error([] { parse_clip_selection("3,,4", "--accept"); }, "'' is not a segment id");
  expect_input_error([] { parse_clip_selection("0", "--accept"); }, "'0' is not a segment id");
  expect_input_error([] { parse_clip_selection("5,5", "--accept"); },
                     "segment id 5 is listed twice");

  const std::string dir = test::scratch_dir("gltf_export_names");
  write_file_atomically(dir + "/names.txt", "# id name\n3 wave left\r\n\n12\tpunch\n");
  const auto text = read_clip_names(dir + "/names.txt");
  CHECK(text == std::map<int, std::string>{{3, "wave left"}, {12, "punch"}});
  write_file_atomically(dir + "/names.json", R"({"3": "wave", "12": " punch "})");
  CHECK(read_clip_names(dir + "/names.json") ==
        std::map<int, std::string>{{3, "wave"}, {12, "punch"}});
  write_file_atomically(dir + "/bad1.txt", "3 wave\n4\n");
  expect_input_error([&] { read_clip_names(dir + "/bad1.txt"); },
                     "bad1.txt:2: segment 4 has no name");
  write_file_atomically(dir + "/bad2.txt", "3 wave\nthree x\n");
  expect_input_error([&] { read_clip_names(dir + "/bad2.txt"); },
                     "bad2.txt:2: 'three' is not a segment id");
  write_file_atomically(dir + "/bad3.txt", "3 wave\n3 punch\n");
  expect_input_error([&] { read_clip_names(dir + "/bad3.txt"); },
                     "bad3.txt:2: segment 3 is named twice");
  write_file_atomically(dir + "/bad4.json", R"({"3": ""})");
  expect_input_error([&] { read_clip_names(dir + "/bad4.json"); },
                     "the name of segment 3 is empty");
  write_file_atomically(dir + "/bad5.json", R"({"three": "x"})");
  expect_input_error([&] { read_clip_names(dir + "/bad5.json"); },
                     "key 'three' is not a segment id");
  write_file_atomically(dir + "/bad6.json", R"({"3": "x",)");
  expect_input_error([&] { read_clip_names(dir + "/bad6.json"); }, "bad6.json: not valid JSON");
}

TEST_CASE("bad export input gives a one-line error and writes nothing") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const std::vector<TruthSpan> spans =
      read_truth_csv(test::source_path("assets/takes/sample.truth.csv"), take.fps);
  const SegmentsFile good = segments_for(take, {spans[0], spans[1], spans[2]});
  const std::string dir = test::scratch_dir("gltf_export_bad");
  const std::string existing = dir + "/existing.glb";
  const std::string absent = dir + "/absent.glb";
  write_file_atomically(existing, "previous contents");

  // Each case: the segments file, the selection and names, and the expected message. The
  // export goes to both an existing file (must stay unchanged) and a new one (must not appear).
  const auto refuse = [&](const SegmentsFile& segments, const ClipSelection& selection,
                          const std::map<int, std::string>& names, const std::string& expected) {
    for (const std::string& out : {existing, absent}) {
      expect_input_error(
          [&] {
            const auto clips =
                clips_from_segments(take, segments, "s.json", selection, names, "n.txt");
            write_glb(out, take, clips, default_state_machine(clip_names(clips)));
          },
          expected);
    }
    CHECK(read_bytes(existing) == "previous contents");
    CHECK(!std::filesystem::exists(absent));
    CHECK(std::distance(std::filesystem::directory_iterator(dir),
                        std::filesystem::directory_iterator()) == 1);
  };

  SegmentsFile outside = good;
  outside.segments[2].end_frame = take.frame_count + 1;
  refuse(outside, {}, {},
         "s.json: clip 'right_leg_03' (segment 3, frames 190-1550) ends after the take's last "
         "frame 1549");
  SegmentsFile before = good;
  before.segments[0].start_frame = 0;
  refuse(before, {}, {}, "starts before the take's first frame 1");
  SegmentsFile zero = good;
  zero.segments[1].end_frame = zero.segments[1].start_frame;
  refuse(zero, {}, {}, "clip 'right_arm_02' (segment 2, frames 94-94) has zero length");
  SegmentsFile overlap = good;
  overlap.segments[1].start_frame = overlap.segments[0].end_frame - 1;
  refuse(overlap, {}, {},
         "clip 'left_arm_01' (segment 1, frames 31-73) and clip 'right_arm_02' (segment 2, frames "
         "72-161) overlap");
  refuse(good, {}, {{1, "same"}, {3, "same"}}, "have the same name");
  refuse(good, {}, {{1, "right_arm_02"}}, "have the same name");  // a given name taking a default
  refuse(good, {}, {{1, "tab\there"}}, "control character");
  refuse(good, {}, {{9, "nine"}}, "n.txt: names segment 9 ('nine'), which s.json does not have");
  refuse(good, parse_clip_selection("2,7", "--accept"), {}, "s.json: has no segment 7");
  SegmentsFile no_segments = good;
  no_segments.segments.clear();
  refuse(no_segments, {}, {}, "no clip to export");
  SegmentsFile twice = good;
  twice.segments[2].id = 1;
  refuse(twice, {}, {}, "segment id 1 is used by two segments");
  // A segments file made for another take: name, frame count, rate.
  SegmentsFile other = good;
  other.take = "/elsewhere/86_01.amc";
  refuse(other, {}, {}, "s.json: was made for take '86_01.amc', not 'sample.bvh'");
  SegmentsFile frames = good;
  frames.native_frames = 1500;
  refuse(frames, {}, {}, "was made for a take of 1500 native frames; sample.bvh has 1549");
  SegmentsFile rate = good;
  rate.native_fps = 120.0;
  refuse(rate, {}, {}, "was made for a take at 120 fps; sample.bvh is at 30 fps");

  // A bad state machine is refused by the writer itself, before writing.
  const auto clips = clips_from_segments(take, good, "s.json", {}, {}, "");
  StateMachine machine = default_state_machine(clip_names(clips));
  machine.transitions.push_back({0, 7, {ConditionKind::kOnEnd, ""}});
  expect_input_error([&] { write_glb(existing, take, clips, machine); },
                     "names a state that does not exist");
  CHECK(read_bytes(existing) == "previous contents");

  // Clips sharing only a boundary frame are fine, and a good export replaces the file whole.
  SegmentsFile touching = good;
  touching.segments[1].start_frame = touching.segments[0].end_frame;
  const auto touching_clips = clips_from_segments(take, touching, "s.json", {}, {}, "");
  write_glb(existing, take, touching_clips, default_state_machine(clip_names(touching_clips)));
  CHECK(read_bytes(existing).substr(0, 4) == "glTF");
  CHECK(parse_glb(read_bytes(existing)).animations.size() == 3);
}

TEST_CASE("--accept non-overlapping keeps the most confident segments that do not overlap") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  // (id, first, last native frame, confidence): 4 then 2 then 5 are taken; 1 overlaps 2 and
  // 3 overlaps 4 (sharing only frame 90 with 2 would have been fine).
  const int rows[5][3] = {{1, 10, 50}, {2, 40, 90}, {3, 90, 120}, {4, 100, 130}, {5, 20, 30}};
  const double confidence[5] = {0.5, 0.9, 0.4, 0.95, 0.6};
  std::vector<TruthSpan> spans(5);
  for (int k = 0; k < 5; ++k) {
    spans[static_cast<std::size_t>(k)].start_frame = rows[k][1] - 1;
    spans[static_cast<std::size_t>(k)].end_frame = rows[k][2] - 1;
    spans[static_cast<std::size_t>(k)].arm = "left";
  }
  SegmentsFile file = segments_for(take, spans);
  for (int k = 0; k < 5; ++k)
    file.segments[static_cast<std::size_t>(k)].segment.confidence = confidence[k];
  const std::vector<ExportClip> clips = clips_from_segments(
      take, file, "s.json", parse_clip_selection("non-overlapping", "--accept"), {}, "");
  REQUIRE(clips.size() == 3);
  CHECK(clips[0].segment_id == 5);
  CHECK(clips[1].segment_id == 2);
  CHECK(clips[2].segment_id == 4);
  // Without the rule the same file is refused.
  expect_input_error([&] { clips_from_segments(take, file, "s.json", ClipSelection{}, {}, ""); },
                     "overlap");
  // Segment 3 starting on segment 2's last frame is kept once 4 is out of the way.
  file.segments[3].segment.confidence = 0.1;
  const auto touching = clips_from_segments(
      take, file, "s.json", parse_clip_selection("non-overlapping", "--accept"), {}, "");
  REQUIRE(touching.size() == 3);
  CHECK(touching[2].segment_id == 3);
  CHECK(touching[2].start_frame == touching[1].end_frame);
}

TEST_CASE("typed clips carry their motion type and variation; one state per type holds them") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const std::vector<TruthSpan> spans =
      read_truth_csv(test::source_path("assets/takes/sample.truth.csv"), take.fps);
  SegmentsFile segments = segments_for(take, spans);
  // The truth label is the type: every "punch", "wave", "kick" span; others untyped.
  const std::map<std::string, int> type_of = {{"punch", 0}, {"wave", 1}, {"kick", 2}};
  std::string ids;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    const auto t = type_of.find(spans[k].label);
    if (t == type_of.end() && spans[k].label != "point") continue;
    segments.segments[k].segment.type = t == type_of.end() ? -1 : t->second;
    ids += (ids.empty() ? "" : ",") + std::to_string(k + 1);
  }
  const std::vector<ExportClip> clips =
      clips_from_segments(take, segments, "s.json", parse_clip_selection(ids, "--accept"), {}, "");
  std::map<int, int> seen;
  for (const ExportClip& c : clips) {
    if (c.type < 0) {
      CHECK(c.variation == -1);
      continue;
    }
    CHECK(c.variation == seen[c.type]++);  // clips are in take order: variations count up
  }
  REQUIRE(seen.size() == 3);
  const int punches = seen[0];
  CHECK(punches >= 2);

  const StateMachine machine =
      group_states_by_type(default_state_machine(clip_names(clips)), clip_types(clips), {{0, "punch"}},
                           {{0, VariationOrder::kRandom}});
  const tinygltf::Model m = parse_glb(build_glb(take, clips, machine));
  for (std::size_t a = 0; a < clips.size(); ++a) {
    const tinygltf::Value& x = m.animations[a].extras.Get("labanseg");
    if (clips[a].type < 0) {
      CHECK_FALSE(x.Has("type"));
      CHECK_FALSE(x.Has("variation"));
    } else {
      CHECK(x.Get("type").GetNumberAsInt() == clips[a].type);
      CHECK(x.Get("variation").GetNumberAsInt() == clips[a].variation);
    }
  }
  // The scene's state machine: the punch state lists every punch clip, at random.
  const tinygltf::Value& sm = m.scenes[0].extras.Get("labanseg").Get("state_machine");
  int punch_state = -1;
  for (std::size_t s = 0; s < sm.Get("states").ArrayLen(); ++s) {
    if (sm.Get("states").Get(static_cast<int>(s)).Get("name").Get<std::string>() == "punch") punch_state = static_cast<int>(s);
  }
  REQUIRE(punch_state >= 0);
  const tinygltf::Value& punch = sm.Get("states").Get(punch_state);
  CHECK(punch.Get("type").GetNumberAsInt() == 0);
  CHECK(punch.Get("order").Get<std::string>() == "random");
  REQUIRE(punch.Get("variations").ArrayLen() == static_cast<std::size_t>(punches));
  for (int v = 0; v < punches; ++v) {
    const int clip = punch.Get("variations").Get(v).GetNumberAsInt();
    CHECK(clips[static_cast<std::size_t>(clip)].type == 0);
    CHECK(clips[static_cast<std::size_t>(clip)].variation == v);
  }
  CHECK(sm.Get("states").ArrayLen() == machine.states.size());
  CHECK(machine.states.size() == clips.size() - static_cast<std::size_t>(punches + seen[1] + seen[2]) + 3);
}
