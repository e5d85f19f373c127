// BVH reader: the real perform-effort corpus, hand-made fixtures with world positions worked out
// by hand, and malformed files that must fail with the right line and a useful message.
#include "labanseg/authoring/io/bvh_loader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::string fixture(const std::string& name) {
  return test::source_path("tests/fixtures/bvh/" + name);
}

// World position of `joint` on `frame`, metres.
Eigen::Vector3d world(const Take& take, int frame, const std::string& joint) {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> rotation;
  forward_kinematics(take, frame, position, rotation);
  const int j = take.skeleton.find(joint);
  REQUIRE_MESSAGE(j >= 0, "no joint " << joint);
  return position[static_cast<std::size_t>(j)];
}

void check_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tolerance = 1e-9) {
  CHECK_MESSAGE((got - want).norm() <= tolerance,
                "got (" << got.transpose() << "), want (" << want.transpose() << ")");
}

// The message of the InputError `parse_bvh(text)` throws ("" when it does not throw).
std::string error_of(const std::string& text, const std::string& path = "t.bvh") {
  try {
    parse_bvh(text, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string load_error(const std::string& name) {
  try {
    load_bvh(fixture(name));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Checks an error is one line starting "PATH:LINE: " and holding every `parts`.
void check_error(const std::string& what, const std::string& path, int line,
                 const std::vector<std::string>& parts) {
  INFO("error: " << what);
  REQUIRE_FALSE(what.empty());
  CHECK(what.rfind(path + ":" + std::to_string(line) + ": ", 0) == 0);
  CHECK(what.find('\n') == std::string::npos);
  for (const std::string& part : parts) CHECK_MESSAGE(what.find(part) != std::string::npos, part);
}

int declared_frames(const std::string& text) {
  const std::size_t at = text.find("Frames:");
  return std::stoi(text.substr(at + 7));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Real data
// ---------------------------------------------------------------------------------------------

TEST_CASE("every perform-effort BVH loads with the shared skeleton, its frame count and rate") {
  LABANSEG_REQUIRE_SHARED_DATA();
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(test::data_path("perform-effort"))) {
    if (entry.path().extension() == ".bvh") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  REQUIRE(paths.size() == 163);

  std::vector<std::string> at_60;
  for (const std::string& path : paths) {
    INFO(path);
    const Take take = load_bvh(path);
    CHECK(take.format == TakeFormat::kBvh);
    CHECK(take.source == path);
    // 28 joints with channels (the "28 joints" of the data README) plus 5 End Sites.
    REQUIRE(take.skeleton.joint_count() == 33);
    int with_channels = 0;
    int end_sites = 0;
    std::size_t channels = 0;
    for (const Joint& joint : take.skeleton.joints) {
      channels += joint.channels.size();
      if (!joint.channels.empty()) ++with_channels;
      if (joint.name.size() > 4 && joint.name.substr(joint.name.size() - 4) == "_end") {
        ++end_sites;
        CHECK(joint.channels.empty());
      }
    }
    CHECK(with_channels == 28);
    CHECK(end_sites == 5);
    CHECK(channels == 87);
    CHECK(take.frame_count == declared_frames(read_file_bytes(path)));
    if (take.fps == 60.0) {
      at_60.push_back(fs::path(path).filename().string());
    } else {
      CHECK(take.fps == 30.0);  // Frame Time 0.03333334, snapped to the whole rate
    }
    REQUIRE(take.notes.size() == 1);
    CHECK(take.notes[0].find("metres") != std::string::npos);
    CHECK(take.notes[0].find("centimetres") == std::string::npos);
    // Upright on every frame: head above hips above both feet (a rotation-order slip flips this).
    const WorldTracks world = forward_kinematics(take);
    const int head = take.skeleton.find("Head");
    const int hips = take.skeleton.find("Hips");
    const int left_foot = take.skeleton.find("LeftFoot");
    const int right_foot = take.skeleton.find("RightFoot");
    int upright = 0;
    for (int f = 0; f < take.frame_count; ++f) {
      const double hy = world.position_at(f, hips).y();
      upright += world.position_at(f, head).y() > hy && hy > world.position_at(f, left_foot).y() &&
                 hy > world.position_at(f, right_foot).y();
    }
    CHECK(upright == take.frame_count);
  }
  CHECK(at_60 == std::vector<std::string>{"Pointing_0_0_0_0.bvh"});
}

TEST_CASE("a perform-effort clip: hierarchy, channel order, metres and the first frame") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_bvh(test::data_path("perform-effort/Picking_-1_-1_-1_0.bvh"));
  CHECK(take.frame_count == 117);
  const Skeleton& s = take.skeleton;
  REQUIRE(s.find("Hips") == 0);
  CHECK(s.joints[0].parent == -1);
  CHECK(s.joints[0].channels == std::vector<Channel>{Channel::kXposition, Channel::kYposition,
                                                     Channel::kZposition, Channel::kZrotation,
                                                     Channel::kXrotation, Channel::kYrotation});
  const Joint& leg = s.joints[static_cast<std::size_t>(s.find("LeftLeg"))];
  CHECK(s.joints[static_cast<std::size_t>(leg.parent)].name == "LeftUpLeg");
  CHECK(leg.rest_translation.y() == doctest::Approx(0.569914));  // metres, as in the file
  const Joint& tip = s.joints[static_cast<std::size_t>(s.find("LeftHandIndex3_end"))];
  CHECK(s.joints[static_cast<std::size_t>(tip.parent)].name == "LeftHandIndex3");
  check_near(tip.rest_translation, {-0.004284, 0.038165, 0.000551});
  // Frame 1 of the file: root 0.436308 1.273767 0.406573, Z 0.648499, X -2.347771, Y -177.252.
  const LocalTransform& root = take.local_at(0, 0);
  check_near(root.translation, {0.436308, 1.273767, 0.406573});
  const double d = 3.14159265358979323846 / 180.0;
  const Eigen::Quaterniond want = Eigen::AngleAxisd(0.648499 * d, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(-2.347771 * d, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(-177.252 * d, Eigen::Vector3d::UnitY());
  CHECK(root.rotation.angularDistance(want) < 1e-9);
}

TEST_CASE("Bandai-Namco BVH: position channels replace the OFFSET, so bones keep their length") {
  LABANSEG_REQUIRE_SHARED_DATA();
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(test::data_path("bandai1"))) {
    if (entry.path().extension() == ".bvh") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  REQUIRE(paths.size() == 98);
  for (const std::string& path : paths) {
    INFO(path);
    const Take take = load_bvh(path);
    CHECK(take.fps == 30.0);
    REQUIRE(take.notes.size() == 1);  // centimetres; no fallback note
    CHECK(take.notes[0].find("centimetres") != std::string::npos);
    // Every bone (joint to parent) is as long as its OFFSET on every frame, not twice it; Hips
    // (under the all-zero joint_Root) carries the body's translation and is left out.
    const WorldTracks world = forward_kinematics(take);
    double worst = 0.0;
    for (int j = 0; j < take.skeleton.joint_count(); ++j) {
      const Joint& joint = take.skeleton.joints[static_cast<std::size_t>(j)];
      if (joint.parent < 0 || joint.name == "Hips") continue;
      const double rest = joint.rest_translation.norm();
      for (int f = 0; f < take.frame_count; ++f) {
        const double length =
            (world.position_at(f, j) - world.position_at(f, joint.parent)).norm();
        worst = std::max(worst, std::fabs(length - rest));
      }
    }
    CHECK(worst < 1e-6);
  }
  // dataset-1_bow_normal_001: the forearm (UpperArm_L -> LowerArm_L, OFFSET 24.3286 cm) and world
  // heads from Blender 3.4's BVH importer (scale 0.01, Z-up turned back to Y-up: (x, z, -y)),
  // frames 1 and 70 as Blender numbers them (file rows 1 and 70).
  const Take take = load_bvh(test::data_path("bandai1/dataset-1_bow_normal_001.bvh"));
  CHECK(take.frame_count == 138);
  for (int f : {0, 69}) {
    CHECK((world(take, f, "LowerArm_L") - world(take, f, "UpperArm_L")).norm() ==
          doctest::Approx(0.243286).epsilon(1e-6));
  }
  const double tolerance = 2e-6;  // metres: Blender printed 6 decimals and works in float32
  check_near(world(take, 0, "Hips"), {0.000408, 0.939915, 0.000640}, tolerance);
  check_near(world(take, 0, "UpperArm_L"), {0.099354, 1.311511, -0.011412}, tolerance);
  check_near(world(take, 0, "LowerArm_L"), {0.153507, 1.074334, -0.012948}, tolerance);
  check_near(world(take, 0, "Hand_L"), {0.232576, 0.875487, 0.049498}, tolerance);
  check_near(world(take, 0, "Head"), {-0.002878, 1.413400, -0.036697}, tolerance);
  check_near(world(take, 0, "Foot_R"), {-0.001680, 0.122139, -0.072908}, tolerance);
  check_near(world(take, 69, "Hips"), {0.029695, 0.929748, -0.066517}, tolerance);
  check_near(world(take, 69, "UpperArm_L"), {0.102618, 1.221570, 0.167379}, tolerance);
  check_near(world(take, 69, "LowerArm_L"), {0.287169, 1.085174, 0.086602}, tolerance);
  check_near(world(take, 69, "Hand_L"), {0.106443, 0.954724, 0.090161}, tolerance);
  check_near(world(take, 69, "Head"), {-0.010750, 1.281025, 0.236130}, tolerance);
  check_near(world(take, 69, "Foot_R"), {-0.001881, 0.120512, -0.073087}, tolerance);
}

// ---------------------------------------------------------------------------------------------
// Hand-made fixtures with known world positions (metres)
// ---------------------------------------------------------------------------------------------

TEST_CASE("a two-joint chain: intrinsic rotations in channel order, positions added to OFFSET") {
  const Take take = load_bvh(fixture("good_chain.bvh"));
  REQUIRE(take.skeleton.joint_count() == 3);
  CHECK(take.skeleton.joints[2].name == "B_end");
  CHECK(take.skeleton.joints[2].parent == 1);
  CHECK(take.fps == 25.0);
  CHECK(take.frame_count == 3);
  // Frame 1: rest pose.
  check_near(world(take, 0, "A"), {0, 0, 0});
  check_near(world(take, 0, "B"), {0, 1, 0});
  check_near(world(take, 0, "B_end"), {0, 2, 0});
  // Frame 2: root at (1,2,3) turned 90 deg about Z, B turned 90 deg about X:
  //   B = (1,2,3) + Rz90 (0,1,0) = (0,2,3);  end = B + Rz90 Rx90 (0,1,0) = B + (0,0,1).
  check_near(world(take, 1, "A"), {1, 2, 3});
  check_near(world(take, 1, "B"), {0, 2, 3});
  check_near(world(take, 1, "B_end"), {0, 2, 4});
  // Frame 3: root Z 90 then X 90 (intrinsic): Rz90 Rx90 (0,1,0) = (0,0,1). The extrinsic
  // reading Rx90 Rz90 would give (-1,0,0).
  check_near(world(take, 2, "B"), {0, 0, 1});
  check_near(world(take, 2, "B_end"), {0, 0, 2});
}

TEST_CASE("channel orders other than ZXY, rotations listed before positions, a 1-channel joint") {
  const Take take = load_bvh(fixture("good_orders.bvh"));
  REQUIRE(take.skeleton.joint_count() == 4);
  CHECK(take.skeleton.joints[0].channels ==
        std::vector<Channel>{Channel::kXrotation, Channel::kYrotation, Channel::kZrotation,
                             Channel::kXposition, Channel::kYposition, Channel::kZposition});
  CHECK(take.skeleton.joints[2].channels == std::vector<Channel>{Channel::kZrotation});
  check_near(world(take, 0, "Q_end"), {2, 1, 0});
  // Frame 2: root X 90 then Y 90: P = Rx90 Ry90 (0,1,0) = (0,0,1); Q = P + Rx90 Ry90 (1,0,0) =
  // (0,1,1); Q_end = Q + (0,1,0).
  check_near(world(take, 1, "P"), {0, 0, 1});
  check_near(world(take, 1, "Q"), {0, 1, 1});
  check_near(world(take, 1, "Q_end"), {0, 2, 1});
  // Frame 3: root moved to (5,0,0); P: Y 90 then Z 90; Q: Z 90.
  //   Q = P + Ry90 Rz90 (1,0,0) = (5,1,0) + (0,1,0);  Q_end = Q + Ry90 Rz180 (1,0,0) = Q + (0,0,1).
  check_near(world(take, 2, "R"), {5, 0, 0});
  check_near(world(take, 2, "P"), {5, 1, 0});
  check_near(world(take, 2, "Q"), {5, 2, 0});
  check_near(world(take, 2, "Q_end"), {5, 2, 1});
}

TEST_CASE("a 6-channel child joint: its position channels replace its OFFSET") {
  const Take take = load_bvh(fixture("good_six_channel_child.bvh"));
  REQUIRE(take.skeleton.joint_count() == 3);
  CHECK(take.skeleton.joints[1].channels.size() == 6);
  check_near(take.skeleton.joints[1].rest_translation, {0, 1, 0});
  // Frame 1: Prop's channels are (0,0,0) and not 0 on every frame: Prop sits at the origin.
  check_near(world(take, 0, "Prop"), {0, 0, 0});
  check_near(world(take, 0, "Prop_end"), {0, 0, 1});
  // Frame 2: Prop at (1,2,3) (not (0,1,0) + (1,2,3)), turned Y 90: end = Prop + Ry90 (0,0,1).
  check_near(world(take, 1, "Prop"), {1, 2, 3});
  check_near(world(take, 1, "Prop_end"), {2, 2, 3});
  // Frame 3: Hips Z 90; Prop at Rz90 (1,0,0) = (0,1,0), turned X 90:
  //   end = Prop + Rz90 Rx90 (0,0,1) = Prop + (1,0,0).
  check_near(world(take, 2, "Prop"), {0, 1, 0});
  check_near(world(take, 2, "Prop_end"), {1, 1, 0});
  CHECK(take.notes.size() == 1);  // the unit note only: no fallback
}

TEST_CASE("non-root position channels equal to the OFFSET on every frame keep bones their length") {
  // Bandai-Namco style: every joint has 6 channels and writes its OFFSET into them.
  const Take take = parse_bvh(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT B\n{\nOFFSET 0 2 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.1\n0 0 0 0 0 0 0 2 0 0 0 0\n5 0 0 0 0 0 0 2 0 90 0 0\n",
      "six.bvh");
  check_near(world(take, 0, "B"), {0, 2, 0});  // not (0, 4, 0)
  check_near(world(take, 0, "B_end"), {0, 3, 0});
  check_near(world(take, 1, "A"), {5, 0, 0});
  check_near(world(take, 1, "B"), {5, 2, 0});
  check_near(world(take, 1, "B_end"), {4, 2, 0});  // B turned Z 90: (0,1,0) -> (-1,0,0)
  CHECK(take.notes.size() == 1);
}

TEST_CASE("fallback: non-root position channels 0 on every frame keep a non-zero OFFSET, noted") {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT B\n{\nOFFSET 0 2 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.1\n0 0 0 0 0 0 0 0 0 0 0 0\n1 0 0 0 0 0 0 0 0 90 0 0\n";
  const Take take = parse_bvh(text, "zeros.bvh");
  check_near(world(take, 0, "B"), {0, 2, 0});
  check_near(world(take, 1, "B"), {1, 2, 0});
  check_near(world(take, 1, "B_end"), {0, 2, 0});
  REQUIRE(take.notes.size() == 2);
  CHECK(take.notes[1].find("'B'") != std::string::npos);
  CHECK(take.notes[1].find("OFFSET is kept") != std::string::npos);
  // The root has no fallback: its position channels replace its OFFSET even when all 0.
  std::string moved_root = text;
  const std::string zero_offset = "ROOT A\n{\nOFFSET 0 0 0";
  moved_root.replace(moved_root.find(zero_offset), zero_offset.size(), "ROOT A\n{\nOFFSET 7 0 0");
  const Take root = parse_bvh(moved_root, "root.bvh");
  check_near(world(root, 0, "A"), {0, 0, 0});
}

TEST_CASE("two ROOTs are two root joints; an End Site directly under a root") {
  const Take take = load_bvh(fixture("good_two_roots.bvh"));
  std::vector<std::string> names;
  std::vector<int> parents;
  for (const Joint& j : take.skeleton.joints) {
    names.push_back(j.name);
    parents.push_back(j.parent);
  }
  CHECK(names == std::vector<std::string>{"Left", "LeftTip", "LeftTip_end", "Right", "Right_end"});
  CHECK(parents == std::vector<int>{-1, 0, 1, -1, 3});
  CHECK(take.fps == 120.0);  // Frame Time 0.0083333
  // Each root's position channels replace its OFFSET ((1,0,0) and (-1,0,0), kept as rest).
  check_near(take.skeleton.joints[0].rest_translation, {1, 0, 0});
  check_near(world(take, 0, "Left"), {0, 0, 0});
  check_near(world(take, 0, "LeftTip_end"), {0, 2, 0});
  check_near(world(take, 0, "Right_end"), {1, 0, 0});
  // Frame 2: Left at (0,0,2), LeftTip X 90; Right at (0,3,0), turned Y 90.
  check_near(world(take, 1, "Left"), {0, 0, 2});
  check_near(world(take, 1, "LeftTip_end"), {0, 1, 3});
  check_near(world(take, 1, "Right"), {0, 3, 0});
  check_near(world(take, 1, "Right_end"), {0, 3, -1});
}

TEST_CASE("CRLF, tabs, scientific notation; a skeleton taller than 10 units is read as cm") {
  const Take take = load_bvh(fixture("good_crlf_tabs_sci.bvh"));
  REQUIRE(take.skeleton.joint_count() == 3);
  CHECK(take.skeleton.joints[0].name == "Hips");
  CHECK(take.skeleton.joints[1].name == "Spine");
  CHECK(take.fps == 30.0);
  REQUIRE(take.notes.size() == 1);
  CHECK(take.notes[0].find("centimetres") != std::string::npos);
  CHECK(take.notes[0].find("75") != std::string::npos);
  check_near(take.skeleton.joints[1].rest_translation, {0, 0.5, 0});
  // Frame 1: root at (1.0e+02, -2E1, +3.5e-1) cm.
  check_near(world(take, 0, "Hips"), {1.0, -0.2, 0.0035}, 1e-12);
  check_near(world(take, 0, "Spine_end"), {1.0, 0.55, 0.0035}, 1e-12);
  // Frame 2: root Z 9.0e+01; Spine rotations -0.0 and 1e-300 degrees.
  check_near(world(take, 1, "Spine"), {-0.5, 0, 0}, 1e-12);
  check_near(world(take, 1, "Spine_end"), {-0.75, 0, 0}, 1e-12);
}

TEST_CASE("lone CR line ends, a byte order mark, lower-case keywords and names with spaces") {
  const std::string text =
      "\xEF\xBB\xBFhierarchy\rROOT Left Hand {\r OFFSET 0 0 0\r CHANNELS 1 zrotation\r"
      " end site { OFFSET 1 0 0 }\r}\rmotion\rframes: 2\rframe time: 0.5\r90\r-90\r";
  const Take take = parse_bvh(text, "cr.bvh");
  REQUIRE(take.skeleton.joint_count() == 2);
  CHECK(take.skeleton.joints[0].name == "Left Hand");
  CHECK(take.skeleton.joints[1].name == "Left Hand_end");
  CHECK(take.fps == 2.0);
  check_near(world(take, 0, "Left Hand_end"), {0, 1, 0});
  check_near(world(take, 1, "Left Hand_end"), {0, -1, 0});
  // Several End Sites under one joint get distinct names.
  const Take two = parse_bvh(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n",
      "two_ends.bvh");
  REQUIRE(two.skeleton.joint_count() == 3);
  CHECK(two.skeleton.joints[1].name == "A_end");
  CHECK(two.skeleton.joints[2].name == "A_end_2");
}

// ---------------------------------------------------------------------------------------------
// Malformed files: "PATH:LINE: what was expected / found", one line
// ---------------------------------------------------------------------------------------------

TEST_CASE("malformed fixture files name the line and what was wrong") {
  const auto check_fixture = [](const std::string& name, int line,
                                const std::vector<std::string>& parts) {
    check_error(load_error(name), fixture(name), line, parts);
  };
  check_fixture("bad_truncated.bvh", 8, {"ends inside joint 'B'", "opened on line 7", "'}'"});
  check_fixture("bad_frames_too_many.bvh", 21,
                {"data row 3", "'Frames:' on line 17 says 2 frames", "has 3 data rows"});
  check_fixture("bad_frames_too_few.bvh", 17,
                {"says 5 frames", "only 3 data rows", "last on line 21"});
  check_fixture("bad_row_length.bvh", 20, {"frame 2 has 11 values, expected 9"});
  check_fixture("bad_number.bvh", 21,
                {"expected a number", "value 5 of frame 3", "Xrotation of 'A'", "'9O'"});
  check_fixture("bad_nan.bvh", 20, {"finite number", "value 4 of frame 2", "'nan'"});
  check_fixture("bad_channels.bvh", 9, {"CHANNELS 9", "joint 'B'", "0 to 6"});
  check_fixture("bad_empty.bvh", 1, {"empty file", "HIERARCHY"});
  check_fixture("bad_random_bytes.bvh", 1, {"expected 'HIERARCHY'", "\\x0F\\xA2"});
  check_fixture("bad_no_motion.bvh", 15, {"ends after the hierarchy", "expected 'MOTION'"});
  check_fixture("bad_braces.bvh", 16, {"unbalanced braces", "'}'"});
  check_fixture("bad_keyword.bvh", 9, {"unknown keyword 'CHANELS'", "joint 'B'", "OFFSET"});
  check_fixture("bad_frame_time.bvh", 18, {"Frame Time", "at least 0.0001"});
}

TEST_CASE("malformed text: numbers, sizes, structure") {
  const std::string header = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n";
  const std::string ok = header + "MOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  REQUIRE(error_of(ok).empty());

  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: 0.1\n-inf\n"), "t.bvh", 10,
              {"finite number", "'-inf'"});
  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: 0.1\n1e400\n"), "t.bvh", 10,
              {"out of range"});
  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: 0.1\n2e10\n"), "t.bvh", 10,
              {"out of range"});
  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: nan\n0\n"), "t.bvh", 9,
              {"finite number", "Frame Time"});
  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: -0.1\n0\n"), "t.bvh", 9,
              {"at least 0.0001"});
  check_error(error_of(header + "MOTION\nFrames: 0\nFrame Time: 0.1\n"), "t.bvh", 8,
              {"at least one frame"});
  check_error(error_of(header + "MOTION\nFrames: -3\nFrame Time: 0.1\n"), "t.bvh", 8,
              {"at least one frame"});
  check_error(error_of(header + "MOTION\nFrames: 2.5\nFrame Time: 0.1\n"), "t.bvh", 8,
              {"whole number", "'2.5'"});
  check_error(error_of(header + "MOTION\nFrames: 200000000\nFrame Time: 0.1\n0\n"), "t.bvh", 8,
              {"too large", "200000000"});
  check_error(error_of(header + "MOTION\nFrames: 99999999999999999999\nFrame Time: 0.1\n"), "t.bvh",
              8, {"whole number"});
  check_error(error_of(header + "MOTION\nFrame Time: 0.1\n"), "t.bvh", 8,
              {"expected 'Frames:'", "'Frame'"});
  check_error(error_of(header + "MOTION\nFrames: 1\n"), "t.bvh", 8,
              {"expected 'Frame Time:'", "the end of the file"});
  check_error(error_of(header + "MOTION\nFrames: 1\nFrame Time: 0.1\n"), "t.bvh", 8,
              {"says 1 frames but only 0 data rows"});
  check_error(error_of(header), "t.bvh", 6, {"expected 'MOTION'"});
  check_error(error_of("HIERARCHY\nMOTION\n"), "t.bvh", 2, {"before any ROOT"});
  check_error(error_of("HIERARCHY\n"), "t.bvh", 1, {"expected 'ROOT'"});
  check_error(error_of("   \n\t\r\n"), "t.bvh", 1, {"empty file"});
  // Inside the hierarchy.
  const auto hierarchy = [](const std::string& body) {
    return "HIERARCHY\nROOT A\n{\n" + body + "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  };
  check_error(error_of(hierarchy("OFFSET 0 0\nCHANNELS 1 Xrotation\n")), "t.bvh", 5,
              {"OFFSET component", "'CHANNELS'"});
  check_error(error_of(hierarchy("OFFSET 0 0 1.5.1\nCHANNELS 1 Xrotation\n")), "t.bvh", 4,
              {"OFFSET", "'1.5.1'"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 2 Xrotation Xrotation\n")), "t.bvh", 5,
              {"Xrotation is listed twice"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Wrotation\n")), "t.bvh", 5,
              {"channel name", "'Wrotation'"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS -1\n")), "t.bvh", 5, {"0 to 6"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 7 Xrotation\n")), "t.bvh", 5,
              {"CHANNELS 7", "0 to 6"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 0\n")), "t.bvh", 7,
              {"no joint has CHANNELS"});
  check_error(error_of(hierarchy("CHANNELS 1 Xrotation\n")), "t.bvh", 5, {"without an OFFSET"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nEnd Site\n{\n"
                                 "CHANNELS 1 Xrotation\n}\n")),
              "t.bvh", 8, {"End Site has no CHANNELS"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nEnd Zone\n{\n}\n")), "t.bvh",
              6, {"expected 'End Site'"});
  check_error(
      error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT A\n{\nOFFSET 0 0 0\n}\n")),
      "t.bvh", 6, {"'A' is used twice", "first on line 2"});
  check_error(
      error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT\n{\nOFFSET 0 0 0\n}\n")),
      "t.bvh", 6, {"expected a joint name"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT B\nOFFSET 0 0 0\n")),
              "t.bvh", 7, {"expected '{' after 'B'", "'OFFSET'"});
  check_error(error_of(hierarchy("OFFSET 0 0 0\nCHANNELS 1 Xrotation\nROOT B\n")), "t.bvh", 6,
              {"'ROOT' inside joint 'A'"});
  check_error(error_of("HIERARCHY\nJOINT A\n"), "t.bvh", 2, {"expected 'ROOT' or 'MOTION'"});
}

TEST_CASE("more than 1000 joints is refused at the joint that goes over") {
  std::string text = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j <= 1000; ++j) text += "JOINT J" + std::to_string(j) + "\n{\nOFFSET 0 0 0\n}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  // J1000 is the 1001st joint, declared on line 5 + 4 * 999 + 1.
  check_error(error_of(text), "t.bvh", 4002, {"more than 1000 joints"});
}

TEST_CASE("every truncation of a good file is either a take or a one-line InputError") {
  const std::string text = read_file_bytes(fixture("good_two_roots.bvh"));
  int parsed = 0;
  for (std::size_t n = 0; n <= text.size(); ++n) {
    try {
      const Take take = parse_bvh(std::string_view(text).substr(0, n), "cut.bvh");
      ++parsed;
      CHECK(take.frame_count == 2);
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.rfind("cut.bvh:", 0) == 0);
      CHECK(what.find('\n') == std::string::npos);
    }
  }
  // The whole file, the file without its last newline, and the one whose last value "90" is cut
  // to "9" are complete takes; every other cut is an error.
  CHECK(parsed == 3);
}
