// ASF/AMC reader: hand-made skeletons with positions worked out by hand, malformed files with
// the exact line of the error, and the real CMU (86, 13) and HDM05 takes.
#include "labanseg/authoring/io/asf_amc_loader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::string fixture(const std::string& name) {
  return test::source_path("tests/fixtures/asf/" + name);
}

// The InputError message of loading (asf, amc), or "(no error)".
std::string load_error(const std::string& asf, const std::string& amc) {
  try {
    load_asf_amc(asf, amc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parse_error(const std::string& asf, const std::string& amc) {
  try {
    parse_asf_amc(asf, "mem.asf", amc, "mem.amc");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

Eigen::Vector3d position(const WorldTracks& world, const Take& take, int frame, const char* joint) {
  const int j = take.skeleton.find(joint);
  REQUIRE_MESSAGE(j >= 0, "no joint " << joint);
  return world.position_at(frame, j);
}

void check_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tolerance = 1e-12) {
  CHECK_MESSAGE((got - want).norm() <= tolerance,
                "got (" << got.transpose() << "), want (" << want.transpose() << ")");
}

// An ASF whose one bone (or chain of bones) hangs off the root; lengths in metres
// (`length 0.0254`), angles in degrees.
std::string one_bone_asf(const std::string& root_order, const std::string& bone_lines) {
  return ":units\n  length 0.0254\n  angle deg\n:root\n  order " + root_order +
         "\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    id 1\n"
         "    name b\n" +
         bone_lines + "  end\n:hierarchy\n  begin\n    root b\n  end\n";
}

// World bone lengths are the same on every frame, relative to frame 0 (FK consistency).
void check_constant_bone_lengths(const Take& take, const WorldTracks& world) {
  double worst = 0.0;
  for (int j = 0; j < take.skeleton.joint_count(); ++j) {
    const int p = take.skeleton.joints[static_cast<std::size_t>(j)].parent;
    if (p < 0) continue;
    const double rest = (world.position_at(0, j) - world.position_at(0, p)).norm();
    for (int f = 1; f < take.frame_count; ++f) {
      const double len = (world.position_at(f, j) - world.position_at(f, p)).norm();
      worst = std::max(worst, std::abs(len - rest) / std::max(rest, 1e-3));
    }
  }
  CHECK(worst <= 1e-9);
}

void check_roles(const Take& take) {
  const RoleMap roles = take_roles(take);
  CHECK(roles.has_required());
  CHECK(roles.has_legs());
  CHECK(describe_role(take.skeleton, roles, JointRole::kLeftWrist) == "left_wrist=lwrist");
  CHECK(describe_role(take.skeleton, roles, JointRole::kRightElbow) == "right_elbow=rradius");
  CHECK(describe_role(take.skeleton, roles, JointRole::kPelvis) == "pelvis=root");
}

}  // namespace

TEST_CASE("two-bone fixture: axis rotation, dof subset 'rz rx', radians, positions by hand") {
  const Take take = load_asf_amc(fixture("two_bone.asf"), fixture("two_bone.amc"), 60.0);
  CHECK(take.format == TakeFormat::kAsfAmc);
  CHECK(take.fps == 60.0);
  REQUIRE(take.frame_count == 4);
  REQUIRE(take.skeleton.joint_count() == 4);
  const std::vector<std::string> names = {"root", "upper", "lower", "lower_end"};
  for (int j = 0; j < 4; ++j)
    CHECK(take.skeleton.joints[static_cast<std::size_t>(j)].name ==
          names[static_cast<std::size_t>(j)]);
  CHECK(take.skeleton.joints[1].parent == 0);
  CHECK(take.skeleton.joints[2].parent == 1);
  CHECK(take.skeleton.joints[3].parent == 2);
  CHECK(take.skeleton.joints[0].channels.size() == 6);
  CHECK(take.skeleton.joints[1].channels ==
        std::vector<Channel>{Channel::kZrotation, Channel::kXrotation});
  CHECK(take.skeleton.joints[3].channels.empty());
  // Rest pose: a joint sits at the end of its parent bone; `length 0.0254` makes units metres.
  check_near(take.skeleton.joints[1].rest_translation, {0, 0, 0});
  check_near(take.skeleton.joints[2].rest_translation, {0, 10, 0});
  check_near(take.skeleton.joints[3].rest_translation, {5, 0, 0});

  const WorldTracks world = forward_kinematics(take);
  // Frame 1: no rotation, root translated to (1, 2, 3).
  check_near(position(world, take, 0, "upper"), {1, 2, 3});
  check_near(position(world, take, 0, "lower"), {1, 12, 3});
  check_near(position(world, take, 0, "lower_end"), {6, 12, 3});
  // Frame 2: root ry = 90 deg; upper rz = 90 deg about its axis C = Rz(90), i.e. Rz(90);
  // lower absent (zero motion). upper end = Ry90 Rz90 (0,10,0) = (0,0,10); lower end adds
  // Ry90 Rz90 (5,0,0) = (0,5,0).
  check_near(position(world, take, 1, "lower"), {0, 0, 10});
  check_near(position(world, take, 1, "lower_end"), {0, 5, 10});
  // Frame 3: upper rx = 90 deg in its C frame: C Rx90 C^-1 = Ry90, which leaves the vertical
  // bone in place (ignoring C would give Rx90 and (0,0,10)); lower ry = 90 deg: lower's world
  // rotation is Ry180, so its end is (0,10,0) + (-5,0,0).
  check_near(position(world, take, 2, "lower"), {0, 10, 0});
  check_near(position(world, take, 2, "lower_end"), {-5, 10, 0});
  // Frame 4 (bone lines in another order): rz then rx, both 90 deg: M = Rx90 Rz90 and
  // C M C^-1 = Rz90 Rx90, so upper ends at (0,0,10) (the other order would give (0,-10,0)).
  check_near(position(world, take, 3, "lower"), {0, 0, 10});
  check_near(position(world, take, 3, "lower_end"), {0, 5, 10});
  check_constant_bone_lengths(take, world);
}

TEST_CASE("CRLF line endings give the same take as LF") {
  const std::string asf = read_file_bytes(fixture("two_bone.asf"));
  const std::string amc = read_file_bytes(fixture("two_bone.amc"));
  auto crlf = [](const std::string& s) {
    std::string out;
    for (char c : s) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
    return out;
  };
  const Take lf = parse_asf_amc(asf, "a.asf", amc, "a.amc");
  const Take dos = parse_asf_amc(crlf(asf), "a.asf", crlf(amc), "a.amc");
  REQUIRE(dos.frame_count == lf.frame_count);
  REQUIRE(dos.local.size() == lf.local.size());
  for (std::size_t i = 0; i < lf.local.size(); ++i) {
    CHECK(dos.local[i].translation == lf.local[i].translation);
    CHECK(dos.local[i].rotation.coeffs() == lf.local[i].rotation.coeffs());
  }
}

TEST_CASE("root rotations compose in the sequence of the root 'order' line") {
  // order ... RZ RY RX: rz applies first, then ry: Ry90 Rz90 (1,0,0) = (0,1,0). Composing
  // x, y, z instead would give Rz90 Ry90 (1,0,0) = (0,0,-1).
  const std::string asf =
      one_bone_asf("TX TY TZ RZ RY RX", "    direction 1 0 0\n    length 1\n    axis 0 0 0 XYZ\n");
  const Take take = parse_asf_amc(asf, "r.asf", "1\nroot 0 0 0 90 90 0\n", "r.amc");
  const WorldTracks world = forward_kinematics(take);
  check_near(position(world, take, 0, "b_end"), {0, 1, 0});
  CHECK(take.skeleton.joints[0].channels[3] == Channel::kZrotation);
}

TEST_CASE("a bone's axis order string sets how its C composes") {
  // axis 90 0 90 ZYX: C = Rx90 Rz90 (z first), whose x axis is (0,0,1): rx = 90 deg becomes a
  // world Rz90 and the bone (1,0,0) ends at (0,1,0). With XYZ, C's x axis is (0,1,0) and the
  // end would be (0,0,-1).
  const std::string asf = one_bone_asf(
      "TX TY TZ RX RY RZ", "    direction 1 0 0\n    length 1\n    axis 90 0 90 ZYX\n    dof rx\n");
  const Take take = parse_asf_amc(asf, "z.asf", "1\nroot 0 0 0 0 0 0\nb 90\n", "z.amc");
  const WorldTracks world = forward_kinematics(take);
  check_near(position(world, take, 0, "b_end"), {0, 1, 0});
}

TEST_CASE("translation and length dofs of a bone") {
  // b: axis Rz90, dof tx l; "b 1 2": b starts at C (1,0,0) = (0,1,0) and is 1 + 2 long.
  const std::string asf =
      one_bone_asf("TX TY TZ RX RY RZ",
                   "    direction 0 1 0\n    length 1\n    axis 0 0 90 XYZ\n    dof tx l\n");
  const Take take = parse_asf_amc(asf, "t.asf", "1\nroot 0 0 0 0 0 0\nb 1 2\n2\n", "t.amc");
  const WorldTracks world = forward_kinematics(take);
  check_near(position(world, take, 0, "b"), {0, 1, 0});
  check_near(position(world, take, 0, "b_end"), {0, 4, 0});
  check_near(position(world, take, 1, "b_end"), {0, 1, 0});  // absent bone: zero motion
}

TEST_CASE("CMU length rule: value / length unit * 0.0254 metres, also for AMC translations") {
  const std::string asf =
      ":units\n  length 0.45\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n"
      "  position 0.45 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    name b\n"
      "    direction 0 1 0\n    length 0.9\n  end\n:hierarchy\n  begin\n    root b\n  end\n";
  const Take take = parse_asf_amc(asf, "u.asf", "1\nroot 0 4.5 0 0 0 0\n", "u.amc");
  const WorldTracks world = forward_kinematics(take);
  check_near(take.skeleton.joints[0].rest_translation, {0.0254, 0, 0}, 1e-15);
  check_near(position(world, take, 0, "root"), {0.0254, 0.254, 0}, 1e-15);
  check_near(position(world, take, 0, "b_end"), {0.0254, 0.254 + 0.0508, 0}, 1e-15);
  CHECK(take.fps == 120.0);  // the default AMC rate
}

TEST_CASE("malformed ASF files: one line naming the file, the line and the problem") {
  const std::string amc = fixture("two_bone.amc");
  struct Case {
    const char* file;
    int line;
    const char* message;
  };
  const Case cases[] = {
      {"bad_section.asf", 5, "unknown section ':skeleton'"},
      {"bad_hierarchy_bone.asf", 18, "bone 'lhand' in :hierarchy is not defined in :bonedata"},
      {"bad_no_bonedata.asf", 7, "file ends without a :bonedata section"},
      {"bad_bone_no_end.asf", 15,
       "':hierarchy' in the bone begun at line 9 (expected 'end' first)"},
      {"bad_bone_eof.asf", 14, "file ends in the bone begun at line 9 (expected 'end')"},
      {"bad_hierarchy_eof.asf", 18, "file ends in the :hierarchy begun at line 17"},
      {"bad_dof.asf", 14, "unknown dof 'rw'"},
      {"bad_number.asf", 12, "bad number '1O' for length"},
      {"bad_nan.asf", 11, "direction 'nan' is not finite"},
      {"bad_axis_order.asf", 13, "bad axis order 'XXZ'"},
      {"bad_unconnected.asf", 17, "bone 'spare' is not connected to the root"},
  };
  for (const Case& c : cases) {
    const std::string what = load_error(fixture(c.file), amc);
    const std::string prefix = fixture(c.file) + ":" + std::to_string(c.line) + ": ";
    CAPTURE(what);
    CHECK(what.rfind(prefix, 0) == 0);
    CHECK(what.find(c.message) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK(load_error(fixture("empty.asf"), amc) ==
        fixture("empty.asf") + ": empty file (expected an ASF skeleton)");
}

TEST_CASE("malformed AMC files: one line naming the file, the line and the problem") {
  const std::string asf = fixture("two_bone.asf");
  struct Case {
    const char* file;
    int line;
    const char* message;
  };
  const Case cases[] = {
      {"bad_count.amc", 10, "bone 'upper': found 1 value, expected 2 (dof rz rx)"},
      {"bad_bone.amc", 6, "bone 'lhand' is not in the ASF skeleton"},
      {"bad_frame_gap.amc", 8, "frame number 3, expected 2"},
      {"bad_value.amc", 10, "bad number 'x1' for bone 'upper' (value 2 of 2)"},
      {"bad_nan.amc", 11, "value 'inf' of bone 'lower' is not finite"},
      {"bad_before_frame.amc", 4, "expected a frame number before bone values, found 'root'"},
      {"bad_keyword.amc", 3, "unknown AMC keyword ':POSITIONS'"},
      {"bad_duplicate.amc", 11, "bone 'upper' appears twice in frame 2"},
  };
  for (const Case& c : cases) {
    const std::string what = load_error(asf, fixture(c.file));
    const std::string prefix = fixture(c.file) + ":" + std::to_string(c.line) + ": ";
    CAPTURE(what);
    CHECK(what.rfind(prefix, 0) == 0);
    CHECK(what.find(c.message) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK(load_error(asf, fixture("empty.amc")) ==
        fixture("empty.amc") + ": empty file (expected AMC motion)");
  CHECK(load_error(asf, fixture("missing.amc")).find("cannot open") != std::string::npos);
}

TEST_CASE("absurd sizes are refused before any large allocation") {
  // 1001 bones in a chain: the 1001st 'begin' is refused.
  std::string asf = ":units\n  length 0.0254\n:root\n  order TX TY TZ RX RY RZ\n:bonedata\n";
  int line = 5;
  int too_many_line = 0;
  for (int b = 1; b <= 1001; ++b) {
    if (b == 1001) too_many_line = line + 1;
    asf +=
        "  begin\n    name b" + std::to_string(b) + "\n    direction 0 1 0\n    length 1\n  end\n";
    line += 5;
  }
  asf += ":hierarchy\n  begin\n    root b1\n";
  for (int b = 1; b < 1001; ++b)
    asf += "    b" + std::to_string(b) + " b" + std::to_string(b + 1) + "\n";
  asf += "  end\n";
  CHECK(parse_error(asf, "1\n") ==
        "mem.asf:" + std::to_string(too_many_line) + ": more than 1000 bones");

  // 1000 bones are accepted: 1002 joints (root, bones, one tip), so 9980 frames fit in the
  // 10 million joint samples and frame 9981 is refused by the first scan.
  std::string asf1000 = asf;
  const std::size_t cut = asf1000.find("  begin\n    name b1001\n");
  asf1000.erase(cut, asf1000.find(":hierarchy") - cut);
  asf1000.erase(asf1000.find("    b1000 b1001\n"), 16);
  std::string amc;
  for (int f = 1; f <= 10000; ++f) amc += std::to_string(f) + "\n";
  CHECK(parse_error(asf1000, amc) ==
        "mem.amc:9981: more than 9980 frames (10000000 joint samples) for this skeleton");
  const Take small = parse_asf_amc(asf1000, "a.asf", "1\n2\n", "a.amc");
  CHECK(small.skeleton.joint_count() == 1002);
  CHECK(small.frame_count == 2);

  CHECK(parse_error(one_bone_asf("TX TY TZ RX RY RZ", "    direction 1 0 0\n    length 1\n"),
                    "99999999999999999999999\n") ==
        "mem.amc:1: frame number '99999999999999999999999' is too large");
}

TEST_CASE("random bytes and truncated files give InputError, never a crash") {
  const std::string asf = read_file_bytes(fixture("two_bone.asf"));
  const std::string amc = read_file_bytes(fixture("two_bone.amc"));
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  int errors = 0, loaded = 0;
  auto attempt = [&](const std::string& a, const std::string& m) {
    try {
      const Take take = parse_asf_amc(a, "f.asf", m, "f.amc");
      forward_kinematics(take);
      ++loaded;
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
      ++errors;
    }
  };
  for (int i = 0; i < 300; ++i) {
    std::string noise(next() % 600, '\0');
    for (char& c : noise) c = static_cast<char>(next() & 0xff);
    attempt(noise, amc);
    attempt(asf, noise);
    // Flip a few bytes of the valid files.
    std::string a = asf, m = amc;
    for (int k = 0; k < 3; ++k) a[next() % a.size()] = static_cast<char>(next() & 0xff);
    for (int k = 0; k < 3; ++k) m[next() % m.size()] = static_cast<char>(next() & 0xff);
    attempt(a, m);
  }
  for (std::size_t n = 0; n <= asf.size(); n += 7) attempt(asf.substr(0, n), amc);
  for (std::size_t n = 0; n <= amc.size(); n += 3) attempt(asf, amc.substr(0, n));
  CHECK(errors > 600);
  CHECK(loaded > 10);
}

TEST_CASE("cmu86: 86_01 loads at 120 fps with 4579 frames, upright, roles found") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take =
      load_asf_amc(test::data_path("cmu86/86.asf"), test::data_path("cmu86/86_01.amc"));
  CHECK(take.format == TakeFormat::kAsfAmc);
  CHECK(take.fps == 120.0);
  CHECK(take.frame_count == 4579);
  CHECK(take.skeleton.joint_count() == 31 + 7);  // root, 30 bones, 7 leaf tips
  CHECK(take.skeleton.find("lhand_end") < 0);    // lhand has a child (lfingers)
  CHECK(take.skeleton.find("lfingers_end") >= 0);
  check_roles(take);

  // Rest pose: a plausible human. Toe tips to the end of the head bone measure 1.59 m; the
  // head bone ends below the crown, so the subject stands about 1.65-1.7 m.
  Take rest = take;
  rest.frame_count = 1;
  rest.local.resize(static_cast<std::size_t>(rest.skeleton.joint_count()));
  for (int j = 0; j < rest.skeleton.joint_count(); ++j) {
    rest.local[static_cast<std::size_t>(j)] = {
        rest.skeleton.joints[static_cast<std::size_t>(j)].rest_translation,
        rest.skeleton.joints[static_cast<std::size_t>(j)].rest_rotation};
  }
  const WorldTracks rest_world = forward_kinematics(rest);
  double lowest = 1e9;
  for (int j = 0; j < rest.skeleton.joint_count(); ++j)
    lowest = std::min(lowest, rest_world.position_at(0, j).y());
  const double rest_height = position(rest_world, rest, 0, "head_end").y() - lowest;
  CHECK(rest_height > 1.5);
  CHECK(rest_height < 1.8);

  // Frame 1 root = the AMC values (17.3866 18.0959 0.17894) / 0.45 * 0.0254.
  const WorldTracks world = forward_kinematics(take);
  check_near(position(world, take, 0, "root"),
             Eigen::Vector3d(17.3866, 18.0959, 0.17894) / 0.45 * 0.0254, 1e-12);
  // Frame 1 stands upright: head above the pelvis, feet lowest, hands apart at the sides.
  const Eigen::Vector3d pelvis = position(world, take, 0, "root");
  const Eigen::Vector3d head = position(world, take, 0, "head");
  CHECK(head.y() - pelvis.y() > 0.5);
  CHECK(head.y() - pelvis.y() < 0.7);
  CHECK(std::hypot(head.x() - pelvis.x(), head.z() - pelvis.z()) < 0.15);
  int lowest_joint = 0;
  for (int j = 0; j < take.skeleton.joint_count(); ++j) {
    if (world.position_at(0, j).y() < world.position_at(0, lowest_joint).y()) lowest_joint = j;
  }
  const std::string& lowest_name =
      take.skeleton.joints[static_cast<std::size_t>(lowest_joint)].name;
  CAPTURE(lowest_name);
  CHECK((lowest_name.find("toes") != std::string::npos ||
         lowest_name.find("foot") != std::string::npos));
  CHECK(std::abs(world.position_at(0, lowest_joint).y()) < 0.1);  // on the floor
  const double hands =
      (position(world, take, 0, "lwrist") - position(world, take, 0, "rwrist")).norm();
  CHECK(hands > 0.25);
  CHECK(hands < 0.9);
  CHECK(position(world, take, 0, "lwrist").y() < position(world, take, 0, "lhumerus").y());
  check_constant_bone_lengths(take, world);
}

TEST_CASE("cmu13: 13_29 (CRLF line endings) loads with 4592 frames, roles found") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string amc = read_file_bytes(test::data_path("cmu13/13_29.amc"));
  REQUIRE(amc.find("\r\n") != std::string::npos);
  const Take take =
      load_asf_amc(test::data_path("cmu13/13.asf"), test::data_path("cmu13/13_29.amc"));
  CHECK(take.frame_count == 4592);
  CHECK(take.fps == 120.0);
  CHECK(take.skeleton.joint_count() == 38);
  check_roles(take);
  const WorldTracks world = forward_kinematics(take);
  // The take opens standing: head 0.5-0.7 m above the pelvis.
  const double head_up =
      position(world, take, 0, "head").y() - position(world, take, 0, "root").y();
  CHECK(head_up > 0.5);
  CHECK(head_up < 0.7);
  check_constant_bone_lengths(take, world);
}

TEST_CASE("hdm05: HDM_dg skeleton and its 120 Hz take load with 202 frames") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_asf_amc(test::data_path("hdm05/HDM_dg.asf"),
                                 test::data_path("hdm05/HDM_dg_06-03_03_120.amc"));
  CHECK(take.frame_count == 202);
  CHECK(take.skeleton.joint_count() == 38);
  check_roles(take);
  const WorldTracks world = forward_kinematics(take);
  const double head_up =
      position(world, take, 0, "head").y() - position(world, take, 0, "root").y();
  CHECK(head_up > 0.5);
  CHECK(head_up < 0.7);
  check_constant_bone_lengths(take, world);
  // load_take finds the skeleton beside the motion when it is the only .asf there.
  CHECK(load_take(test::data_path("hdm05/HDM_dg_06-03_03_120.amc")).frame_count == 202);
}
