// The synthetic sample take: deterministic, a plausible human whose wrists and ankles follow
// the script, and true spans with the known answer later stages rely on (end-effector speed
// low at span boundaries, high inside); the take round-trips through the BVH writer and reader.
// Also: the committed assets/takes files are exactly what `labanseg make-sample` writes now.
#include "labanseg/authoring/evaluation/synthetic_take.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "labanseg/authoring/io/bvh_loader.h"
#include "labanseg/authoring/io/bvh_writer.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "take_compare.h"
#include "test_data.h"

using namespace labanseg;
using labanseg::test::count_of;
using labanseg::test::max_world_error;

namespace {

const SyntheticTake& default_sample() {
  static const SyntheticTake sample = make_synthetic_take();
  return sample;
}

int joint(const Take& take, const char* name) {
  const int j = take.skeleton.find(name);
  REQUIRE_MESSAGE(j >= 0, "no joint " << name);
  return j;
}

// Speed of `joint` at native frame f, m/s (central difference, one-sided at the ends).
double speed(const Take& take, const WorldTracks& world, int j, int f) {
  const int a = std::max(0, f - 1);
  const int b = std::min(take.frame_count - 1, f + 1);
  return (world.position_at(b, j) - world.position_at(a, j)).norm() * take.fps / (b - a);
}

// The end effectors a span's limb moves.
std::vector<int> effectors(const Take& take, const TruthSpan& span) {
  if (span.arm == "left") return {joint(take, "LeftHand")};
  if (span.arm == "right") return {joint(take, "RightHand")};
  if (span.arm == "both") return {joint(take, "LeftHand"), joint(take, "RightHand")};
  if (span.arm == "left_leg") return {joint(take, "LeftFoot")};
  if (span.arm == "right_leg") return {joint(take, "RightFoot")};
  FAIL("unknown arm '" << span.arm << "'");
  return {};
}

std::string read_bytes(const std::string& path) {
  return read_file_bytes(path, std::size_t(64) << 20);
}

}  // namespace

TEST_CASE("the synthetic take is deterministic for a seed and differs between seeds") {
  const SyntheticTake again = make_synthetic_take();
  const SyntheticTake& first = default_sample();
  CHECK(format_bvh(again.take) == format_bvh(first.take));
  CHECK(format_truth_csv(again.spans) == format_truth_csv(first.spans));

  SyntheticTakeOptions other;
  other.seed = 7;
  const SyntheticTake different = make_synthetic_take(other);
  CHECK(format_truth_csv(different.spans) != format_truth_csv(first.spans));
  CHECK(different.take.source == "synthetic:seed=7");
  CHECK_THROWS_AS(make_synthetic_take(SyntheticTakeOptions{1, 5.0}), std::invalid_argument);
}

TEST_CASE("the synthetic take is a 40-60 s, 30 fps take of 0.8-2.5 s motions between holds") {
  for (std::uint64_t seed : {kDefaultSampleSeed, std::uint64_t(1), std::uint64_t(99)}) {
    CAPTURE(seed);
    SyntheticTakeOptions options;
    options.seed = seed;
    const SyntheticTake sample = make_synthetic_take(options);
    const Take& take = sample.take;
    CHECK(take.fps == 30.0);
    CHECK(take.duration_s() >= 40.0);
    CHECK(take.duration_s() <= 60.0);
    REQUIRE(sample.spans.size() >= 20);
    std::set<std::string> labels, arms;
    for (std::size_t i = 0; i < sample.spans.size(); ++i) {
      const TruthSpan& s = sample.spans[i];
      CAPTURE(i);
      CHECK(s.start_frame >= 0);
      CHECK(s.end_frame < take.frame_count);
      CHECK(s.start_s == doctest::Approx(s.start_frame / take.fps));
      CHECK(s.end_s == doctest::Approx(s.end_frame / take.fps));
      const double length = s.end_s - s.start_s;
      CHECK(length >= 0.8 - 1e-9);  // the script's range, inside DESIGN's 0.67-3.33 s
      CHECK(length <= 2.5 + 0.5 / take.fps);
      if (i > 0) {
        // Non-overlapping, with a hold of at least 0.3 s between motions.
        CHECK(s.start_frame - sample.spans[i - 1].end_frame >= 9);
        CHECK(s.start_frame - sample.spans[i - 1].end_frame <= 30);
      }
      labels.insert(s.label);
      arms.insert(s.arm);
    }
    CHECK(labels == std::set<std::string>{"kick", "pick_up", "point", "press", "punch", "reach",
                                          "throw", "wave"});
    CHECK(arms == std::set<std::string>{"both", "left", "left_leg", "right", "right_leg"});
  }
}

TEST_CASE("the synthetic character is a plausible 1.75 m human with every role detected") {
  const Take& take = default_sample().take;
  const WorldTracks world = forward_kinematics(take);
  const double top = world.position_at(0, joint(take, "Head_end")).y();
  CHECK(top == doctest::Approx(1.75).epsilon(0.02));
  const Eigen::Vector3d ls = world.position_at(0, joint(take, "LeftArm"));
  const Eigen::Vector3d rs = world.position_at(0, joint(take, "RightArm"));
  CHECK((ls - rs).norm() == doctest::Approx(0.36).epsilon(0.05));
  CHECK(ls.x() > rs.x());  // its left is +X
  CHECK(ls.y() == doctest::Approx(1.43).epsilon(0.02));
  for (const Joint& j : take.skeleton.joints)
    CHECK(j.rest_rotation.angularDistance(Eigen::Quaterniond::Identity()) == 0.0);
  const RoleMap roles = take_roles(take);
  CHECK(roles.has_required());
  CHECK(roles.has_legs());
  // It stands on the floor: the toes are within 3 cm of y = 0 at rest.
  CHECK(std::fabs(world.position_at(0, joint(take, "LeftToeBase")).y() - 0.02) < 0.03);
}

TEST_CASE("wrists and ankles follow the scripted paths on every frame") {
  const SyntheticTake& sample = default_sample();
  const Take& take = sample.take;
  const WorldTracks world = forward_kinematics(take);
  REQUIRE(sample.paths.size() == 4);
  for (const ScriptedPath& path : sample.paths) {
    CAPTURE(path.joint);
    const int j = joint(take, path.joint.c_str());
    REQUIRE(path.target.size() == static_cast<std::size_t>(take.frame_count));
    double worst = 0.0, travel = 0.0;
    for (int f = 0; f < take.frame_count; ++f) {
      worst = std::max(worst,
                       (world.position_at(f, j) - path.target[static_cast<std::size_t>(f)]).norm());
      travel = std::max(travel, (path.target[static_cast<std::size_t>(f)] - path.target[0]).norm());
    }
    CHECK(worst < 1e-6);  // the IK reaches every target
    CHECK(travel > 0.5);  // and the script really moves each of them
  }
  // Feet stay planted (within 0.1 mm) except during kicks.
  for (int side = 0; side < 2; ++side) {
    const int ankle = joint(take, side == 0 ? "LeftFoot" : "RightFoot");
    for (int f = 0; f < take.frame_count; ++f) {
      bool kicking = false;
      for (const TruthSpan& s : sample.spans) {
        kicking |= s.label == "kick" && f >= s.start_frame && f <= s.end_frame;
      }
      if (!kicking) {
        const double drift = (world.position_at(f, ankle) - world.position_at(0, ankle)).norm();
        if (drift > 1e-4)
          FAIL_CHECK("ankle " << side << " drifts " << drift << " m on frame " << f);
      }
    }
  }
}

TEST_CASE("end-effector speed is low at span boundaries and high inside spans") {
  const SyntheticTake& sample = default_sample();
  const Take& take = sample.take;
  const WorldTracks world = forward_kinematics(take);
  std::map<std::string, std::vector<double>> peaks;  // label -> peak speed of each span
  for (const TruthSpan& s : sample.spans) {
    CAPTURE(s.label);
    CAPTURE(s.arm);
    CAPTURE(s.start_frame);
    double peak = 0.0, at_start = 1e9, at_end = 1e9;
    for (int j : effectors(take, s)) {
      double peak_j = 0.0;
      for (int f = s.start_frame; f <= s.end_frame; ++f)
        peak_j = std::max(peak_j, speed(take, world, j, f));
      peak = std::max(peak, peak_j);
      // The boundary is a speed minimum, within one frame.
      double start_j = 1e9, end_j = 1e9;
      for (int d = -1; d <= 1; ++d) {
        start_j = std::min(start_j, speed(take, world, j, s.start_frame + d));
        end_j = std::min(end_j, speed(take, world, j, s.end_frame + d));
      }
      at_start = std::min(at_start, start_j);
      at_end = std::min(at_end, end_j);
    }
    CHECK(at_start < 0.06);
    CHECK(at_end < 0.06);
    CHECK(peak > 0.9);
    peaks[s.label].push_back(peak);
  }
  // Holds: every hand moves slowly (idle sway), and the body is never perfectly still.
  const int hands[2] = {joint(take, "LeftHand"), joint(take, "RightHand")};
  double hold_peak = 0.0;
  for (int f = 0; f + 1 < take.frame_count; ++f) {
    bool inside = false;
    for (const TruthSpan& s : sample.spans) inside |= f >= s.start_frame && f <= s.end_frame;
    if (!inside) {
      for (int h : hands) hold_peak = std::max(hold_peak, speed(take, world, h, f));
    }
    double moved = 0.0;
    for (int j = 0; j < take.skeleton.joint_count(); ++j) {
      moved = std::max(moved, (world.position_at(f + 1, j) - world.position_at(f, j)).norm());
    }
    if (moved < 1e-5) FAIL_CHECK("frame " << f << " is perfectly still");
  }
  CHECK(hold_peak < 0.05);
  CHECK(hold_peak > 0.002);
  // Effort Time: sudden punches and throws are far faster than sustained presses.
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  CHECK(mean(peaks["punch"]) > 1.8 * mean(peaks["press"]));
  CHECK(mean(peaks["throw"]) > 2.5 * mean(peaks["press"]));
}

TEST_CASE("other frame rates keep the script's timing in seconds") {
  SyntheticTakeOptions options;
  options.fps = 120.0;
  const SyntheticTake fast = make_synthetic_take(options);
  const SyntheticTake& slow = default_sample();
  REQUIRE(fast.spans.size() == slow.spans.size());
  CHECK(fast.take.duration_s() == doctest::Approx(slow.take.duration_s()).epsilon(0.01));
  for (std::size_t i = 0; i < fast.spans.size(); ++i) {
    CHECK(fast.spans[i].label == slow.spans[i].label);
    CHECK(std::fabs(fast.spans[i].start_s - slow.spans[i].start_s) < 0.2);
  }
}

TEST_CASE("the committed sample take is what make-sample writes now, byte for byte") {
  const std::string dir = test::scratch_dir("make_sample");
  const SyntheticTake written = write_synthetic_sample(SyntheticTakeOptions{}, dir + "/sample.bvh",
                                                       dir + "/sample.truth.csv");
  const std::string bvh = read_bytes(dir + "/sample.bvh");
  const std::string truth = read_bytes(dir + "/sample.truth.csv");
  CHECK(bvh.size() < std::size_t(3) << 20);
  const std::string committed_bvh = test::source_path("assets/takes/sample.bvh");
  const std::string committed_truth = test::source_path("assets/takes/sample.truth.csv");
  REQUIRE_MESSAGE(
      std::filesystem::exists(committed_bvh),
      "missing " << committed_bvh << ": run `labanseg make-sample` from the repository root");
  const bool same_bvh = read_bytes(committed_bvh) == bvh;
  const bool same_truth = read_bytes(committed_truth) == truth;
  CHECK_MESSAGE(same_bvh, committed_bvh << " is stale: regenerate it with `labanseg make-sample`");
  CHECK_MESSAGE(same_truth,
                committed_truth << " is stale: regenerate it with `labanseg make-sample`");
  // No temporary files are left beside the outputs.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  CHECK(files == 2);

  // The files read back as the take and spans the generator made.
  const Take loaded = load_take(committed_bvh);
  CHECK(loaded.frame_count == written.take.frame_count);
  CHECK(loaded.fps == 30.0);
  const std::vector<TruthSpan> spans = read_truth_csv(committed_truth, loaded.fps);
  REQUIRE(spans.size() == written.spans.size());
  for (std::size_t i = 0; i < spans.size(); ++i) {
    CHECK(spans[i].start_frame == written.spans[i].start_frame);
    CHECK(spans[i].end_frame == written.spans[i].end_frame);
    CHECK(spans[i].label == written.spans[i].label);
    CHECK(spans[i].arm == written.spans[i].arm);
  }
}

TEST_CASE("the synthetic take round-trips through the BVH reader within 1e-5 m") {
  const SyntheticTake sample = make_synthetic_take();
  const std::string text = format_bvh(sample.take);
  const Take back = parse_bvh(text, "sample.bvh");
  CHECK(back.skeleton.joint_count() == sample.take.skeleton.joint_count());
  CHECK(back.fps == 30.0);
  const double error = max_world_error(sample.take, back);
  MESSAGE("synthetic take round trip: max world position error " << error << " m");
  CHECK(error < 1e-5);
  // End Sites carry the "<parent>_end" joints; every other joint has its channels.
  CHECK(count_of(text, "End Site") == 5);
  CHECK(count_of(text, "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation") ==
        1);
  CHECK(count_of(text, "CHANNELS 3 Zrotation Xrotation Yrotation") == 21);
  CHECK(text.find("ROOT Hips\n{\n\tOFFSET 0.000000 0.000000 0.000000\n") != std::string::npos);
  CHECK(text.find("Frames: " + std::to_string(sample.take.frame_count) +
                  "\nFrame Time: 0.03333333333\n") != std::string::npos);
  CHECK(text.find("-0.000000") == std::string::npos);
  // Writing what was read gives the same text again.
  CHECK(format_bvh(back) == text);
}
