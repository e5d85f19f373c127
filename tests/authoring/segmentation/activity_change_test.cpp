// Activity changes (activity_change.h): the novelty curve peaks where one activity becomes
// another on a take with a known switch, stays low where one activity goes on, and on CMU 86_01
// its peaks find the hand-made behaviour boundaries (walk, jump, punch...).
#include "labanseg/authoring/segmentation/activity_change.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "arm_tracks_fixture.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// Waving overhead (1.5 Hz side to side), then from `switch_s` on reaching forward and back low
// (0.5 Hz): two activities that flow into each other without a pause.
Vec3f wave_then_reach(double t, double switch_s) {
  if (t < switch_s) {
    return {-0.6f + 0.25f * static_cast<float>(std::sin(2.0 * M_PI * 1.5 * t)), 0.5f, 0.2f};
  }
  const double u = t - switch_s;
  return {-0.4f, -0.9f, 0.3f + 0.4f * static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * 0.5 * u))};
}

double largest(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

TEST_CASE("activity change: one peak where waving becomes reaching, none inside either") {
  const double switch_s = 8.0;
  const BodyTracks mixed = test::make_arm_tracks(16 * 30, [&](double t) { return wave_then_reach(t, switch_s); });
  const PoseDescriptors d = pose_descriptors(mixed);
  CHECK(d.frames() == 16 * 30);
  CHECK(d.dimension == 5 * 6 + 1);  // arms and head (no legs mapped), position and velocity, travel
  const std::vector<double> novelty = activity_novelty(d, 30);
  REQUIRE(novelty.size() == 16u * 30u);
  CHECK(novelty[0] == 0.0);
  CHECK(novelty.back() == 0.0);
  for (double v : novelty) CHECK((v >= 0.0 && v <= 1.0));
  const std::vector<int> peaks = novelty_peaks(novelty, 0.5, 60);
  REQUIRE(peaks.size() == 1u);
  CHECK(std::abs(peaks[0] - switch_s * 30.0) <= 0.3 * 30.0);

  // The same length of waving alone: nothing changes, so the curve stays far below the switch's.
  const BodyTracks waving = test::make_arm_tracks(16 * 30, [](double t) { return wave_then_reach(t, 1e9); });
  CHECK(largest(activity_novelty(pose_descriptors(waving), 30)) < 0.25 * largest(novelty));
}

TEST_CASE("activity change: peaks keep their distance, strongest first") {
  std::vector<double> novelty(200, 0.0);
  novelty[50] = 0.9;
  novelty[70] = 1.0;   // within 60 frames of 50: the weaker one goes
  novelty[150] = 0.4;  // below half of the largest
  novelty[180] = 0.6;
  CHECK(novelty_peaks(novelty, 0.5, 60) == std::vector<int>{70, 180});
  CHECK(novelty_peaks(novelty, 0.3, 20) == std::vector<int>{50, 70, 150, 180});
  CHECK(novelty_peaks(std::vector<double>(10, 0.0), 0.5, 5).empty());
  // Too short a take for the kernel: all zero.
  const BodyTracks short_take = test::make_arm_tracks(40, [](double) { return Vec3f{-0.5f, -1.f, 0.3f}; });
  const std::vector<double> flat = activity_novelty(pose_descriptors(short_take), 30);
  CHECK(std::all_of(flat.begin(), flat.end(), [](double v) { return v == 0.0; }));
}

TEST_CASE("activity change: on CMU 86_01 the peaks find the behaviour boundaries") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path("cmu86/86_01.amc"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  // Interior boundaries of the hand-made behaviours, native frames (1-based) -> 30 Hz frames.
  std::ifstream csv(test::data_path("cmu86/86_01.behaviours.csv"));
  std::string line;
  std::getline(csv, line);  // header
  std::vector<double> boundaries;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string label, start;
    std::getline(row, label, ',');
    std::getline(row, start, ',');
    const double native = std::stod(start) - 1.0;
    if (native > 0.0) boundaries.push_back(native * 30.0 / tracks.native_fps);
  }
  REQUIRE(boundaries.size() >= 5u);
  // A behaviour lasts several motions: a 2 s half-width kernel (at 1 s, lma's behaviour
  // candidates', the peaks mark single jumps and punches: 3 of 6 found, 14 peaks; at 2 s: 5 of
  // 6, 6 peaks; at 3 s: 2 of 6, 3 peaks).
  const int half_width = 60;
  const std::vector<int> peaks =
      novelty_peaks(activity_novelty(pose_descriptors(tracks), half_width), 0.3, 2 * half_width);
  int found = 0;
  for (double b : boundaries) {
    found += std::any_of(peaks.begin(), peaks.end(), [&](int p) { return std::abs(p - b) <= 30.0; }) ? 1 : 0;
  }
  MESSAGE("86_01: " << found << " of " << boundaries.size() << " behaviour boundaries within 1 s of a peak; "
                    << peaks.size() << " peaks");
  CHECK(found * 3 >= static_cast<int>(boundaries.size()) * 2);  // at least two in three
  CHECK(peaks.size() <= 2 * boundaries.size());
}
