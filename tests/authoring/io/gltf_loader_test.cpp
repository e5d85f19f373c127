// glTF / GLB reader: a 3-joint skin under a rotated non-joint "Armature" node, written with
// tinygltf's own writer, sampled at known times (answers worked out by hand below).
#include "labanseg/authoring/io/gltf_loader.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <tiny_gltf.h>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

using namespace labanseg;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Appends float data to buffer 0 and returns a new accessor over it.
int add_accessor(tinygltf::Model& m, const std::vector<float>& values, int type, int components) {
  if (m.buffers.empty()) m.buffers.emplace_back();
  std::vector<unsigned char>& data = m.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  const std::size_t old = data.size();
  data.resize(old + view.byteLength);
  std::memcpy(data.data() + old, values.data(), view.byteLength);
  m.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / static_cast<std::size_t>(components);
  if (type == TINYGLTF_TYPE_SCALAR) {
    a.minValues = {values.front()};
    a.maxValues = {values.back()};
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

void add_channel(tinygltf::Model& m, tinygltf::Animation& anim, int node, const std::string& path,
                 const std::vector<float>& times, const std::vector<float>& values,
                 const std::string& interpolation = "LINEAR") {
  tinygltf::AnimationSampler sampler;
  sampler.input = add_accessor(m, times, TINYGLTF_TYPE_SCALAR, 1);
  const int components = path == "rotation" ? 4 : 3;
  sampler.output = add_accessor(
      m, values, components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, components);
  sampler.interpolation = interpolation;
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(anim.samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = path;
  anim.channels.push_back(channel);
}

// Nodes: 0 "Armature" (not a joint) at (2, 0, 0) turned 90 degrees about +Y, parent of
// 1 "Hips" at (0, 1, 0), parent of 2 "Spine" at (0, 0.5, 0), parent of 3 "Head" at
// (0, 0.5, 0); 4 "Body" holds the skin, whose joints are listed out of order (Head, Hips,
// Spine). Animation "wave": Spine turns from identity (t = 0 s) to 90 degrees about +Z
// (t = 1 s). Animation "idle": Hips translation STEP keys (0,1,0) @0, (0,1.2,0) @0.5,
// (0,1.1,0) @1.
tinygltf::Model three_joint_model() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "labanseg gltf_loader_test";
  const double h = std::sqrt(0.5);
  const auto node = [&](const std::string& name, std::vector<double> t, std::vector<int> children) {
    tinygltf::Node n;
    n.name = name;
    n.translation = std::move(t);
    n.children = std::move(children);
    m.nodes.push_back(n);
  };
  node("Armature", {2, 0, 0}, {1});
  m.nodes[0].rotation = {0, h, 0, h};
  node("Hips", {0, 1, 0}, {2});
  node("Spine", {0, 0.5, 0}, {3});
  node("Head", {0, 0.5, 0}, {});
  node("Body", {}, {});
  m.nodes[4].skin = 0;
  tinygltf::Skin skin;
  skin.name = "rig";
  skin.joints = {3, 1, 2};
  m.skins.push_back(skin);
  tinygltf::Scene scene;
  scene.nodes = {0, 4};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  tinygltf::Animation wave;
  wave.name = "wave";
  const float s = static_cast<float>(std::sin(kPi / 4)), c = static_cast<float>(std::cos(kPi / 4));
  add_channel(m, wave, 2, "rotation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, s, c});
  m.animations.push_back(wave);
  tinygltf::Animation idle;
  idle.name = "idle";
  add_channel(m, idle, 1, "translation", {0.0f, 0.5f, 1.0f}, {0, 1, 0, 0, 1.2f, 0, 0, 1.1f, 0},
              "STEP");
  m.animations.push_back(idle);
  return m;
}

std::string to_text(const tinygltf::Model& m, bool binary) {
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  REQUIRE(writer.WriteGltfSceneToStream(&m, out, !binary, binary));
  return out.str();
}

Eigen::Vector3d world(const Take& take, int frame, int joint) {
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> r;
  forward_kinematics(take, frame, p, r);
  return p[static_cast<std::size_t>(joint)];
}

// Head's world position while Spine has turned by `theta` about +Z (see three_joint_model):
// Spine sits at (2, 1.5, 0); the Armature's 90-degree turn about Y maps (x, y, z) to (z, y, -x).
Eigen::Vector3d head_at(double theta) {
  return Eigen::Vector3d(2.0, 1.5 + 0.5 * std::cos(theta), 0.5 * std::sin(theta));
}

void expect_error(const std::string& bytes, const std::string& text,
                  const std::string& animation = "") {
  try {
    parse_gltf(bytes, "bad.gltf", animation);
    FAIL("expected an InputError containing: " << text);
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.rfind("bad.gltf: ", 0) == 0);
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what.find(text) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("glTF: a 3-joint skin's rotation animation samples to known positions") {
  const Take take = parse_gltf(to_text(three_joint_model(), false), "mem.gltf");
  CHECK(take.format == TakeFormat::kGltf);
  REQUIRE(take.skeleton.joint_count() == 3);
  // Ordered so parents precede children, whatever the skin's order.
  CHECK(take.skeleton.joints[0].name == "Hips");
  CHECK(take.skeleton.joints[1].name == "Spine");
  CHECK(take.skeleton.joints[2].name == "Head");
  CHECK(take.skeleton.joints[0].parent == -1);
  CHECK(take.skeleton.joints[1].parent == 0);
  CHECK(take.skeleton.joints[2].parent == 1);
  CHECK(take.fps == 30.0);
  CHECK(take.frame_count == 31);  // 0 .. 1 s at 30 fps
  // The Armature's transform is baked into the root.
  CHECK(take.skeleton.joints[0].rest_translation.isApprox(Eigen::Vector3d(2, 1, 0), 1e-6));
  CHECK(take.skeleton.joints[1].rest_translation.isApprox(Eigen::Vector3d(0, 0.5, 0), 1e-6));
  for (int f : {0, 10, 15, 30}) {
    const double theta = (kPi / 2) * (f / 30.0);
    CAPTURE(f);
    CHECK((world(take, f, 0) - Eigen::Vector3d(2, 1, 0)).norm() < 1e-6);
    CHECK((world(take, f, 1) - Eigen::Vector3d(2, 1.5, 0)).norm() < 1e-6);
    CHECK((world(take, f, 2) - head_at(theta)).norm() < 1e-6);  // slerp: angle linear in time
  }
  const Eigen::Quaterniond spine = take.local_at(15, 1).rotation;
  CHECK(spine.angularDistance(
            Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()))) < 1e-6);
  CHECK(take.notes.front().find("animation 'wave' (1 of 2), 3 joints from skin 'rig'") !=
        std::string::npos);
}

TEST_CASE("glTF: a named STEP animation, a custom rate, and GLB give the expected samples") {
  const tinygltf::Model model = three_joint_model();
  for (bool binary : {false, true}) {
    CAPTURE(binary);
    const std::string bytes = to_text(model, binary);
    CHECK((bytes.compare(0, 4, "glTF") == 0) == binary);
    const Take take = parse_gltf(bytes, binary ? "mem.glb" : "mem.gltf", "idle", 10.0);
    REQUIRE(take.frame_count == 11);
    CHECK(take.fps == 10.0);
    CHECK(world(take, 0, 0).isApprox(Eigen::Vector3d(2, 1.0, 0), 1e-6));
    CHECK(world(take, 4, 0)
              .isApprox(Eigen::Vector3d(2, 1.0, 0), 1e-6));  // 0.4 s: still the first key
    CHECK(world(take, 5, 0).isApprox(Eigen::Vector3d(2, 1.2, 0), 1e-6));
    CHECK(world(take, 9, 0).isApprox(Eigen::Vector3d(2, 1.2, 0), 1e-6));
    CHECK(world(take, 10, 0).isApprox(Eigen::Vector3d(2, 1.1, 0), 1e-6));
    CHECK(
        world(take, 7, 2).isApprox(Eigen::Vector3d(2, 2.2, 0), 1e-6));  // head above the moved hips
  }
}

TEST_CASE("glTF: CUBICSPLINE keys use their value elements; translations interpolate linearly") {
  tinygltf::Model model = three_joint_model();
  tinygltf::Animation slide;
  slide.name = "slide";
  // (in-tangent, value, out-tangent) per key; the tangents are junk that must not leak in.
  add_channel(model, slide, 1, "translation", {0.0f, 2.0f},
              {9, 9, 9, 0, 1, 0, 9, 9, 9, 7, 7, 7, 0, 1, 4, 7, 7, 7}, "CUBICSPLINE");
  model.animations.push_back(slide);
  const Take take = parse_gltf(to_text(model, false), "mem.gltf", "slide", 4.0);
  REQUIRE(take.frame_count == 9);
  // Hips move along the Armature's local +Z, which the 90-degree Y turn maps to world +X.
  CHECK(world(take, 0, 0).isApprox(Eigen::Vector3d(2, 1, 0), 1e-6));
  CHECK(world(take, 2, 0).isApprox(Eigen::Vector3d(3, 1, 0), 1e-6));
  CHECK(world(take, 8, 0).isApprox(Eigen::Vector3d(6, 1, 0), 1e-6));
  bool noted = false;
  for (const std::string& n : take.notes) noted |= n.find("CUBICSPLINE") != std::string::npos;
  CHECK(noted);
}

TEST_CASE("glTF: without a skin the animated nodes are the joints") {
  tinygltf::Model model = three_joint_model();
  model.skins.clear();
  model.nodes[4].skin = -1;
  const Take take = parse_gltf(to_text(model, false), "mem.gltf");
  REQUIRE(take.skeleton.joint_count() == 1);
  CHECK(take.skeleton.joints[0].name == "Spine");
  CHECK(take.skeleton.joints[0].parent == -1);
  CHECK(world(take, 30, 0).isApprox(Eigen::Vector3d(2, 1.5, 0), 1e-6));
  // Root rotation: the Armature's 90 degrees about Y, then Spine's 90 degrees about Z.
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ());
  CHECK(take.local_at(30, 0).rotation.angularDistance(expected) < 1e-6);
}

TEST_CASE("glTF: bad files give one-line errors naming the problem") {
  const tinygltf::Model good = three_joint_model();
  expect_error("{ not json", "glTF: ");
  expect_error(std::string("glTF") + std::string(16, '\x01'), "GLB: ");
  {
    tinygltf::Model m = good;
    m.animations.clear();
    expect_error(to_text(m, false), "the file has no animation");
  }
  expect_error(to_text(good, false), "no animation named 'run'; the file has: 'wave', 'idle'",
               "run");
  {
    tinygltf::Model m = good;
    m.animations[0].samplers[0].output = 99;
    expect_error(to_text(m, false),
                 "animation 'wave' channel 0 output: accessor 99 is out of range");
  }
  {
    tinygltf::Model m = good;
    m.accessors[static_cast<std::size_t>(m.animations[0].samplers[0].output)].count = 1000;
    expect_error(to_text(m, false), "output: accessor 1 reads bytes 0..16000 of buffer view 1");
  }
  {
    tinygltf::Model m = good;
    m.accessors[static_cast<std::size_t>(m.animations[0].samplers[0].output)].count = 1;
    expect_error(to_text(m, false), "has 1 output values for 2 keys (expected 2)");
  }
  {
    tinygltf::Model m = good;  // key times running backwards
    const int input = m.animations[0].samplers[0].input;
    const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(
        m.accessors[static_cast<std::size_t>(input)].bufferView)];
    const float backwards[2] = {1.0f, 0.0f};
    std::memcpy(m.buffers[0].data.data() + view.byteOffset, backwards, sizeof backwards);
    expect_error(to_text(m, false), "key times decrease at key 1");
  }
  {
    tinygltf::Model m = good;
    m.skins[0].joints = {1, 2, 42};
    expect_error(to_text(m, false), "skin 'rig' lists joint node 42, out of range");
  }
  CHECK_THROWS_WITH_AS(parse_gltf(to_text(good, false), "x.gltf", "", 0.0),
                       doctest::Contains("resampling rate"), InputError);
  CHECK_THROWS_WITH_AS(load_gltf("/nonexistent/take.glb"), doctest::Contains("cannot open file"),
                       InputError);
}

TEST_CASE("glTF: an animation past the sample budget is refused, naming its length") {
  const std::string text = to_text(three_joint_model(), false);  // 'wave': 31 frames x 3 joints
  CHECK(parse_gltf(text, "mem.gltf", "", 30.0, 93).frame_count == 31);
  try {
    parse_gltf(text, "bad.gltf", "", 30.0, 92);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.rfind("bad.gltf: ", 0) == 0);
    CHECK(what.find("lasts 1.0") != std::string::npos);
    CHECK(what.find("exceed the 92 samples accepted") != std::string::npos);
  }
  // What the fuzzer found (CI, 2026-12-18): 1.4 KB of GLB whose keys span 131,072 s, 3.9 million
  // frames at 30 fps, under the default budget; it is the fuzzer's seed now, refused at its budget.
  const std::string slow =
      read_file_bytes(test::source_path("tests/fixtures/gltf/fuzz_long_animation.glb"));
  CHECK_THROWS_WITH_AS(parse_gltf(slow, "slow.glb", "", 30.0, 200000),
                       doctest::Contains("exceed the 200000 samples accepted"), InputError);
}

TEST_CASE("glTF: the committed fixtures load from disk through load_take") {
  const tinygltf::Model model = three_joint_model();
  const bool write = std::getenv("LABANSEG_WRITE_FIXTURES") != nullptr;
  for (const std::string name : {"three_joint_skin.gltf", "three_joint_skin.glb"}) {
    CAPTURE(name);
    const std::string path = test::source_path("tests/fixtures/gltf/" + name);
    const std::string bytes = to_text(model, name.find(".glb") != std::string::npos);
    if (write) std::ofstream(path, std::ios::binary) << bytes;
    CHECK(read_file_bytes(path) == bytes);  // LABANSEG_WRITE_FIXTURES=1 regenerates them
    LoadOptions options;
    options.animation = "wave";
    const Take take = load_take(path, options);
    REQUIRE(take.skeleton.joint_count() == 3);
    CHECK((world(take, 15, 2) - head_at(kPi / 4)).norm() < 1e-6);
  }
}
