// BVH writer: round trips through parse_bvh keep world positions within 1e-5 m on every frame
// (real perform-effort clips, an ASF/AMC take whose rest rotations must be baked),
// Euler angles stay continuous through gimbal lock and full turns, the hierarchy text follows the
// documented rules, and writing is atomic.
#include "labanseg/authoring/io/bvh_writer.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "labanseg/authoring/io/bvh_loader.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "take_compare.h"
#include "test_data.h"

using namespace labanseg;
using labanseg::test::count_of;
using labanseg::test::max_world_error;

namespace {

Take round_trip(const Take& take) {
  return parse_bvh(format_bvh(take), "round-trip.bvh");
}

// A one-joint-chain take whose joint 1 rotates by `rotation(f)` on frame f.
template <typename Rotation>
Take spinning_take(int frames, Rotation rotation) {
  Take take;
  take.source = "spin";
  take.fps = 30.0;
  take.frame_count = frames;
  take.skeleton.joints.push_back(Joint{"Root", -1, {}, {}, {}});
  take.skeleton.joints.push_back(Joint{"Arm", 0, Eigen::Vector3d(0.0, 0.1, 0.0), {}, {}});
  take.skeleton.joints.push_back(Joint{"Arm_end", 1, Eigen::Vector3d(0.3, 0.2, 0.1), {}, {}});
  for (int f = 0; f < frames; ++f) {
    take.local.push_back(
        LocalTransform{Eigen::Vector3d(0.0, 1.0, 0.0), Eigen::Quaterniond::Identity()});
    take.local.push_back(LocalTransform{Eigen::Vector3d(0.0, 0.1, 0.0), rotation(f)});
    take.local.push_back(
        LocalTransform{Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Quaterniond::Identity()});
  }
  return take;
}

// The channel values of the MOTION rows of BVH text, one vector per frame.
std::vector<std::vector<double>> motion_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text.substr(text.find("Frame Time:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream values(line);
    std::vector<double> row;
    for (double v; values >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("perform-effort clips round-trip through the writer and reader within 1e-5 m") {
  LABANSEG_REQUIRE_SHARED_DATA();
  double worst = 0.0;
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_path("perform-effort"))) {
    if (entry.path().extension() != ".bvh") continue;
    const Take take = load_bvh(entry.path().string());
    const double error = max_world_error(take, round_trip(take));
    CAPTURE(entry.path().filename().string());
    CHECK(error < 1e-5);
    worst = std::max(worst, error);
    ++clips;
  }
  MESSAGE(clips << " perform-effort clips: max world position error " << worst << " m");
  CHECK(clips == 163);
}

TEST_CASE("an ASF/AMC take round-trips through the BVH writer and reader within 1e-5 m") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path("hdm05/HDM_dg_06-03_03_120.amc"));
  const Take back = round_trip(take);
  const double error = max_world_error(take, back);
  MESSAGE("HDM05 ASF/AMC round trip: max world position error " << error << " m");
  CHECK(error < 1e-5);
  CHECK(back.fps == doctest::Approx(take.fps));
}

TEST_CASE("rest rotations are not written: the motion keeps the world transforms") {
  Take take = spinning_take(10, [](int f) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * f, Eigen::Vector3d(1, 0, 1).normalized()));
  });
  for (Joint& j : take.skeleton.joints) {
    j.rest_rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()));
  }
  const Take back = round_trip(take);
  for (const Joint& j : back.skeleton.joints) {
    CHECK(j.rest_rotation.angularDistance(Eigen::Quaterniond::Identity()) == 0.0);
  }
  CHECK(max_world_error(take, back) < 1e-5);
  const WorldTracks wa = forward_kinematics(take);
  const WorldTracks wb = forward_kinematics(back);
  for (int f = 0; f < take.frame_count; ++f) {
    CHECK(wa.rotation[static_cast<std::size_t>(f) * 3 + 1].angularDistance(
              wb.rotation[static_cast<std::size_t>(f) * 3 + 1]) < 1e-7);
  }
}

TEST_CASE("Euler angles stay continuous through gimbal lock and full turns") {
  constexpr double kPi = 3.14159265358979323846;
  // About X through +-90 degrees (ZXY gimbal lock), then 720 degrees about Y, then a tumble;
  // the motion itself is continuous (at most 9 degrees a frame).
  const Take take = spinning_take(240, [&](int f) {
    const double t = f / 239.0;
    if (f < 80)
      return Eigen::Quaterniond(Eigen::AngleAxisd(2 * kPi * t * 3, Eigen::Vector3d::UnitX()));
    if (f < 160)
      return Eigen::Quaterniond(
          Eigen::AngleAxisd(4 * kPi * (f - 80) / 79.0, Eigen::Vector3d::UnitY()));
    const double u = (f - 160) / 79.0;
    return Eigen::Quaterniond(Eigen::AngleAxisd(2.5 * u, Eigen::Vector3d(1, 2, 3).normalized())) *
           Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * kPi * u, Eigen::Vector3d::UnitX()));
  });
  const std::string text = format_bvh(take);
  const Take back = parse_bvh(text, "spin.bvh");
  CHECK(max_world_error(take, back) < 1e-5);
  // Columns 6-8 are Arm's Z, X, Y: no jump larger than the motion itself.
  const auto rows = motion_rows(text);
  REQUIRE(rows.size() == 240);
  double largest_step = 0.0;
  for (std::size_t f = 1; f < rows.size(); ++f) {
    for (std::size_t c = 6; c < 9; ++c)
      largest_step = std::max(largest_step, std::fabs(rows[f][c] - rows[f - 1][c]));
  }
  CHECK(largest_step < 20.0);
  // The root's rotation columns of a still root are zero.
  CHECK(rows[100][3] == 0.0);
}

TEST_CASE(
    "position channels, several roots and childless joints are written so the reader agrees") {
  Take take;
  take.source = "mixed";
  take.fps = 24.0;
  take.frame_count = 3;
  take.skeleton.joints.push_back(Joint{"A", -1, Eigen::Vector3d(0.0, 0.9, 0.0), {}, {}});
  take.skeleton.joints.push_back(Joint{"Slider", 0, Eigen::Vector3d(0.1, 0.0, 0.0), {}, {}});
  take.skeleton.joints.push_back(Joint{"Tip", 1, Eigen::Vector3d(0.0, 0.2, 0.0), {}, {}});
  take.skeleton.joints.push_back(Joint{"B root", -1, Eigen::Vector3d(1.0, 0.0, 0.0), {}, {}});
  for (int f = 0; f < 3; ++f) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * f, Eigen::Vector3d(0, 1, 1).normalized()));
    take.local.push_back(LocalTransform{Eigen::Vector3d(0.0, 0.9 + 0.01 * f, 0.0), q});
    take.local.push_back(LocalTransform{Eigen::Vector3d(0.1 + 0.05 * f, 0.0, 0.0), q});  // slides
    take.local.push_back(LocalTransform{Eigen::Vector3d(0.0, 0.2, 0.0), q});
    take.local.push_back(LocalTransform{Eigen::Vector3d(1.0, 0.0, 0.2 * f), q.conjugate()});
  }
  const std::string text = format_bvh(take);
  CHECK(count_of(text, "ROOT ") == 2);
  CHECK(text.find("ROOT B_root") != std::string::npos);  // whitespace in names becomes '_'
  CHECK(count_of(text, "CHANNELS 6") == 3);              // both roots and the sliding joint
  CHECK(count_of(text, "End Site") == 2);                // zero-length ends for Tip and B_root
  const Take back = parse_bvh(text, "mixed.bvh");
  CHECK(back.fps == 24.0);
  CHECK(back.skeleton.find("Tip_end") >= 0);
  for (const Joint& j : take.skeleton.joints) {
    const std::string name = j.name == "B root" ? "B_root" : j.name;
    const int k = back.skeleton.find(name);
    REQUIRE(k >= 0);
    const WorldTracks wa = forward_kinematics(take);
    const WorldTracks wb = forward_kinematics(back);
    for (int f = 0; f < 3; ++f) {
      CHECK((wa.position_at(f, take.skeleton.find(j.name)) - wb.position_at(f, k)).norm() < 1e-5);
    }
  }
}

TEST_CASE("write_bvh replaces a file atomically and reports a path it cannot write") {
  const std::string dir = test::scratch_dir("bvh_writer");
  const std::string path = dir + "/take.bvh";
  const Take take = spinning_take(5, [](int f) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * f, Eigen::Vector3d::UnitZ()));
  });
  { std::ofstream(path) << "old contents"; }
  write_bvh(take, path);
  CHECK(read_file_bytes(path) == format_bvh(take));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  CHECK(files == 1);  // no temporary file left behind
  CHECK_THROWS_WITH_AS(write_bvh(take, dir + "/missing/take.bvh"),
                       doctest::Contains("missing/take.bvh: folder"), InputError);
  Take empty = take;
  empty.frame_count = 0;
  empty.local.clear();
  CHECK_THROWS_AS(format_bvh(empty), InputError);
}
