// FBX reader on files kept in tests/fixtures/fbx/:
// - rig_*.fbx: hand-made ASCII FBX 7.4 (make_fixtures.py) with pre/post-rotations, a rotation
//   pivot and offset, a mesh node and an animated Null, two stacks; rig_expected.json holds the
//   joints' world positions that make_fixtures.py computes from FBX's transform definition.
// - blender_arm_binary.fbx: binary FBX 7.4 written by Blender's exporter (make_blender_fixture.py),
//   with the bone heads Blender itself reported.
// - bad_*.fbx and in-memory damage: one-line errors naming the file.
#include "labanseg/authoring/io/fbx_loader.h"

#include <doctest/doctest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::string fixture(const std::string& name) {
  return test::source_path("tests/fixtures/fbx/" + name);
}

// The message of the InputError `load` throws ("" when it throws none).
template <class Load>
std::string error_of(Load load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Largest distance (metres) between the take's joints and the expected positions of one stack
// (expected joints the stack does not move, and so are not joints of its take, are skipped).
double max_error(const Take& take, const nlohmann::json& frames) {
  const WorldTracks world = forward_kinematics(take);
  REQUIRE(static_cast<int>(frames.size()) == take.frame_count);
  double worst = 0.0;
  for (int f = 0; f < take.frame_count; ++f) {
    for (auto it = frames[static_cast<std::size_t>(f)].begin();
         it != frames[static_cast<std::size_t>(f)].end(); ++it) {
      const int j = take.skeleton.find(it.key());
      if (j < 0) continue;
      const Eigen::Vector3d expected(it.value()[0].get<double>(), it.value()[1].get<double>(),
                                     it.value()[2].get<double>());
      worst = std::max(worst, (world.position_at(f, j) - expected).norm());
    }
  }
  return worst;
}

nlohmann::json expected() {
  std::ifstream in(fixture("rig_expected.json"));
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE(
    "fbx: an ASCII rig with pre/post-rotations, a pivot and an offset follows FBX's transform "
    "chain") {
  const Take take = load_take(fixture("rig_two_stacks_yup_cm.fbx"));
  CHECK(take.format == TakeFormat::kFbx);
  CHECK(take.fps == doctest::Approx(30.0));
  CHECK(take.frame_count == 11);
  // LimbNodes only: the mesh node "Body" and the animated Null "Locator" are left out.
  REQUIRE(take.skeleton.joint_count() == 5);
  for (const char* name : {"Hips", "Spine", "Head", "Arm", "Hand"})
    CHECK(take.skeleton.find(name) >= 0);
  CHECK(take.skeleton.joints[static_cast<std::size_t>(take.skeleton.find("Hand"))].parent ==
        take.skeleton.find("Arm"));
  CHECK(max_error(take, expected()["Wave"]) < 1e-6);
  // Both stacks listed with their lengths; the first is read.
  REQUIRE(take.animations.size() == 2);
  CHECK(take.animations[0].name == "Wave");
  CHECK(take.animations[0].duration_s == doctest::Approx(10.0 / 30.0));
  CHECK(take.animations[0].selected);
  CHECK(take.animations[1].name == "Idle");
  CHECK(take.animations[1].duration_s == doctest::Approx(20.0 / 30.0));
  CHECK_FALSE(take.animations[1].selected);
}

TEST_CASE("fbx: --take chooses a stack; an unknown name lists the stacks with their lengths") {
  LoadOptions options;
  options.animation = "Idle";
  const Take idle = load_take(fixture("rig_two_stacks_yup_cm.fbx"), options);
  CHECK(idle.frame_count == 21);
  CHECK(idle.skeleton.joint_count() == 3);  // Idle moves Hips, Spine and Arm only
  CHECK(idle.animations[1].selected);
  CHECK(max_error(idle, expected()["Idle"]) < 1e-6);
  const std::string what = error_of([] { load_fbx(fixture("rig_two_stacks_yup_cm.fbx"), "Run"); });
  CHECK(what.find("rig_two_stacks_yup_cm.fbx: no animation stack named 'Run'; the file has: 'Wave' "
                  "(0.33 s), 'Idle' (0.67 s)") != std::string::npos);
}

TEST_CASE(
    "fbx: a metre Z-up file and a centimetre Y-up file of one motion give the same positions") {
  const Take yup_cm = load_fbx(fixture("rig_two_stacks_yup_cm.fbx"));
  const Take zup_m = load_fbx(fixture("rig_wave_zup_m.fbx"));
  REQUIRE(zup_m.frame_count == yup_cm.frame_count);
  CHECK(max_error(zup_m, expected()["Wave"]) < 1e-6);
  // The Null that turns the scene Z up is not a joint.
  CHECK(zup_m.skeleton.joint_count() == yup_cm.skeleton.joint_count());
}

TEST_CASE(
    "fbx: a binary file written by Blender's exporter (centimetres, Z up) loads with Blender's "
    "bone heads") {
  const Take take = load_take(fixture("blender_arm_binary.fbx"));
  CHECK(take.fps == doctest::Approx(24.0));
  REQUIRE(take.frame_count == 6);
  REQUIRE(take.skeleton.joint_count() == 3);
  const WorldTracks world = forward_kinematics(take);
  struct Head {
    int frame;
    const char* bone;
    double x, y, z;  // metres, Y up, as make_blender_fixture.py printed them from Blender
  };
  const Head heads[] = {{0, "Root", 0, 1, 0},
                        {0, "UpperArm", 0.2, 1.4, 0},
                        {0, "ForeArm", 0.5, 1.4, 0},
                        {5, "Root", 0.08, 0.96, 0.044721},
                        {5, "UpperArm", 0.28, 1.36, 0.044721},
                        {5, "ForeArm", 0.43, 1.36, -0.215086}};
  for (const Head& h : heads) {
    const int j = take.skeleton.find(h.bone);
    REQUIRE(j >= 0);
    CHECK((world.position_at(h.frame, j) - Eigen::Vector3d(h.x, h.y, h.z)).norm() < 2e-6);
  }
}

TEST_CASE("fbx: Mixamo and Unreal mannequin names map to roles") {
  const auto roles_of = [](std::vector<std::string> names) {
    Take take;
    take.source = "names.fbx";
    for (std::size_t j = 0; j < names.size(); ++j) {
      Joint joint;
      joint.name = names[j];
      joint.parent = j == 0 ? -1 : 0;
      take.skeleton.joints.push_back(joint);
    }
    return take_roles(take);
  };
  const RoleMap mixamo = roles_of(
      {"mixamorig:Hips", "mixamorig:Spine2", "mixamorig:Neck", "mixamorig:Head",
       "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightArm",
       "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg",
       "mixamorig:LeftFoot", "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot"});
  CHECK(mixamo.has_required());
  CHECK(mixamo.has_legs());
  const RoleMap unreal =
      roles_of({"pelvis", "spine_03", "neck_01", "head", "clavicle_l", "upperarm_l", "lowerarm_l",
                "hand_l", "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r", "thigh_l", "calf_l",
                "foot_l", "thigh_r", "calf_r", "foot_r"});
  CHECK(unreal.has_required());
  CHECK(unreal.has_legs());
}

TEST_CASE("fbx: malformed and unusable files give one line naming the file and the problem") {
  struct Case {
    const char* file;
    const char* says;
  };
  const Case cases[] = {
      {"bad_no_animation.fbx", "no skeleton and no animation"},
      {"bad_no_skeleton.fbx", "no skeleton and no animation"},
      {"bad_version_6100.fbx", "FBX ASCII version 6.1 (6100) is not supported"},
      {"bad_truncated_ascii.fbx", "FBX ASCII: "},
      // rig_two_stacks_yup_cm.fbx as the fuzzer mutated it (487 lines of its objects erased):
      // an assertion inside Assimp that aborted the process (fbx_scene.cpp).
      {"bad_assimp_assert.fbx", "FBX ASCII: internal check failed"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of([&] { load_take(fixture(c.file)); });
    INFO(c.file << ": " << what);
    CHECK(what.rfind(fixture(c.file) + ": ", 0) == 0);
    CHECK(what.find(c.says) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }

  // Damage to a good binary file, in memory.
  std::string binary;
  {
    std::ifstream in(fixture("blender_arm_binary.fbx"), std::ios::binary);
    binary.assign(std::istreambuf_iterator<char>(in), {});
  }
  REQUIRE(binary.size() > 1000);
  std::string old_version = binary;
  old_version[23] = static_cast<char>(6100 & 0xff), old_version[24] = static_cast<char>(6100 >> 8);
  // A connection of an object to itself (Assimp would recurse until the stack overflows; found
  // by the fuzzer in an ASCII file): the first "C" record S "OO", L child, L parent gets its
  // child's id as parent.
  std::string self_parent = binary;
  const std::string oo("S\x02\0\0\0OOL", 8);
  const std::size_t link = self_parent.find(oo);
  REQUIRE(link != std::string::npos);
  self_parent.replace(link + oo.size() + 9, 8, self_parent.substr(link + oo.size(), 8));
  const std::string damaged[][2] = {
      {"", "not an FBX file"},
      {"hello", "not an FBX file"},
      {binary.substr(0, 20), "FBX binary file ends inside its header"},
      {binary.substr(0, binary.size() / 2), "FBX binary: "},
      {binary.substr(0, 200), "FBX binary: "},
      {old_version, "FBX binary version 6100 is not supported"},
      {self_parent, "closes a cycle (an object would be its own ancestor)"},
  };
  for (const auto& d : damaged) {
    const std::string what = error_of([&] { parse_fbx(d[0], "damaged.fbx"); });
    INFO(d[1] << ": " << what);
    CHECK(what.rfind("damaged.fbx: ", 0) == 0);
    CHECK(what.find(d[1]) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  // The same in an ASCII file, and a cycle of two: an object's parent made its child too.
  std::string ascii;
  {
    std::ifstream in(fixture("rig_wave_zup_m.fbx"), std::ios::binary);
    ascii.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t line = ascii.find("C: \"OO\",");
  REQUIRE(line != std::string::npos);
  const std::size_t comma = ascii.find(',', line + 8), end = ascii.find('\n', line);
  const std::string child = ascii.substr(line + 8, comma - line - 8), parent = ascii.substr(comma + 1, end - comma - 1);
  std::string ascii_self = ascii, ascii_two = ascii;
  ascii_self.replace(comma + 1, end - comma - 1, child);
  ascii_two.insert(end + 1, "\tC: \"OO\"," + parent + "," + child + "\n");
  for (const std::string* bytes : {&ascii_self, &ascii_two}) {
    const std::string what = error_of([&] { parse_fbx(*bytes, "damaged.fbx"); });
    INFO(what);
    CHECK(what.rfind("damaged.fbx: byte ", 0) == 0);
    CHECK(what.find("closes a cycle") != std::string::npos);
  }
  // The undamaged files have no cycle.
  CHECK(error_of([&] { parse_fbx(ascii, "good.fbx"); }).empty());
  CHECK(error_of([&] { parse_fbx(binary, "good.fbx"); }).empty());
}

namespace {

// An ASCII FBX of `depth` Null models, each the child of the one before.
std::string nested_nulls(int depth) {
  std::string fbx =
      "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n"
      "\tFBXVersion: 7400\n}\nObjects:  {\n";
  for (int i = 0; i < depth; ++i) {
    fbx += "\tModel: " + std::to_string(1000 + i) + ", \"Model::N" + std::to_string(i) +
           "\", \"Null\" {\n\t}\n";
  }
  fbx += "}\nConnections:  {\n\tC: \"OO\",1000,0\n";
  for (int i = 1; i < depth; ++i) {
    fbx += "\tC: \"OO\"," + std::to_string(1000 + i) + "," + std::to_string(999 + i) + "\n";
  }
  return fbx + "}\n";
}

}  // namespace

TEST_CASE("fbx: a file that crashes Assimp is refused, and the process goes on") {
  // Assimp 5.2 converts the node tree recursively: 30000 nested nodes (1.9 MB) overflow its
  // stack (seen at 10000 in a Release build). The read runs in a child process first
  // (fbx_scene.h), so this is an error naming the signal, not a crash of the test.
  const std::string what = error_of([] { parse_fbx(nested_nulls(30000), "deep.fbx"); });
  INFO(what);
  CHECK(what.rfind("deep.fbx: FBX ASCII: Assimp crashed reading the file (signal ", 0) == 0);
  CHECK(what.find("it is corrupt or holds something Assimp 5.2 cannot read") != std::string::npos);
  // A shallow tree of the same shape reads, and is refused for what it lacks.
  CHECK(error_of([] { parse_fbx(nested_nulls(30), "shallow.fbx"); }).find("no skeleton") !=
        std::string::npos);
  // The reader still works after the child died.
  CHECK(error_of([] { load_take(fixture("rig_wave_zup_m.fbx")); }).empty());
}

TEST_CASE("fbx: the sample budget refuses a stack too long to resample") {
  std::ifstream in(fixture("rig_two_stacks_yup_cm.fbx"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string what = error_of([&] { parse_fbx(bytes, "rig.fbx", "", 20); });
  CHECK(what.find("rig.fbx: animation stack 'Wave' lasts") == 0);
  CHECK(what.find("exceed the 20 samples accepted") != std::string::npos);
}

TEST_CASE("fbx: take_extensions lists .fbx and load_take's error names every extension") {
  CHECK(is_take_extension("walk.FBX"));
  CHECK(is_take_extension("walk.fbx"));
  CHECK_FALSE(is_take_extension("walk.asf"));
  const std::string what = error_of([] { load_take("walk.obj"); });
  CHECK(what ==
        "walk.obj: unknown take format '.obj' (expected .bvh, .amc, .c3d, .gltf, .glb, .fbx)");
}
