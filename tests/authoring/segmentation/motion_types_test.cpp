// Motion types (motion_types.h): instances of two motions, at different speeds, come out as two
// types (speed is an instance's Effort, not its type); on CMU 86_01 the hand-made kick spans get
// one type, apart from the punch spans.
#include "labanseg/authoring/segmentation/motion_types.h"

#include <doctest/doctest.h>

#include <cmath>

#include "arm_tracks_fixture.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// One motion of `shape` (0: a wave overhead, 1: a low reach forward) over [start, start + length] s.
struct Instance {
  double start_s, length_s;
  int shape;
};

Vec3f rest() { return {-0.5f, -1.4f, 0.2f}; }

Vec3f pose(double t, const std::vector<Instance>& instances) {
  for (const Instance& in : instances) {
    if (t < in.start_s || t > in.start_s + in.length_s) continue;
    const double u = (t - in.start_s) / in.length_s;     // 0..1 through the motion
    const float lift = static_cast<float>(std::sin(M_PI * u));  // out and back
    if (in.shape == 0) {
      return {-0.6f + 0.3f * static_cast<float>(std::sin(6.0 * M_PI * u)) * lift, -1.4f + 2.0f * lift, 0.2f};
    }
    return {-0.4f, -1.4f + 0.5f * lift, 0.2f + 0.8f * lift};
  }
  return rest();
}

}  // namespace

TEST_CASE("motion types: waves and reaches at different speeds are two types") {
  // wave 1.5 s, reach 1 s, wave 2.5 s (slower), reach 0.6 s (sudden), wave 1 s; rests between.
  const std::vector<Instance> instances = {{0.5, 1.5, 0}, {3.0, 1.0, 1}, {5.0, 2.5, 0}, {8.5, 0.6, 1}, {10.0, 1.0, 0}};
  const BodyTracks tracks = test::make_arm_tracks(12 * 30, [&](double t) { return pose(t, instances); });
  std::vector<Segment> segments;
  for (const Instance& in : instances) {
    Segment s;
    s.start_frame30 = static_cast<int>(std::lround(in.start_s * 30.0));
    s.end_frame30 = static_cast<int>(std::lround((in.start_s + in.length_s) * 30.0));
    segments.push_back(s);
  }
  CHECK(assign_motion_types(tracks, segments) == 2);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    CHECK(segments[i].type == instances[i].shape);  // numbered by first appearance: the wave is 0
    CHECK((segments[i].type_similarity > 0.0 && segments[i].type_similarity <= 1.0));
  }
  // The distances themselves: symmetric, zero on the diagonal, same shape closer than other shape.
  const std::vector<double> d = segment_distances(pose_descriptors(tracks), segments);
  const int n = static_cast<int>(segments.size());
  for (int i = 0; i < n; ++i) {
    CHECK(d[static_cast<std::size_t>(i * n + i)] == 0.0);
    for (int j = 0; j < n; ++j) CHECK(d[static_cast<std::size_t>(i * n + j)] == d[static_cast<std::size_t>(j * n + i)]);
  }
  CHECK(d[0 * n + 2] < d[0 * n + 1]);
  CHECK(d[1 * n + 3] < d[1 * n + 2]);
  std::vector<Segment> none;
  CHECK(assign_motion_types(tracks, none) == 0);
}

TEST_CASE("motion types: CMU 86_01's three kicks are one type, apart from its punches") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path("cmu86/86_01.amc"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  std::vector<Segment> segments;
  std::vector<std::string> labels;
  for (const TruthSpan& s : read_truth_csv(test::data_path("cmu86/86_01.motions.csv"), take.fps)) {
    if (s.label != "kick" && s.label != "punch") continue;
    Segment seg;
    seg.start_frame30 = static_cast<int>(s.start_frame * 30.0 / take.fps);
    seg.end_frame30 = static_cast<int>(s.end_frame * 30.0 / take.fps);
    segments.push_back(seg);
    labels.push_back(s.label);
  }
  REQUIRE(segments.size() == 5u);  // punch, kick, kick, kick, punch
  const int types = assign_motion_types(tracks, segments);
  std::string found;
  for (std::size_t i = 0; i < segments.size(); ++i) found += labels[i] + "=" + std::to_string(segments[i].type) + " ";
  MESSAGE("86_01 kicks and punches: " << types << " types: " << found);
  // The kicks are single motions: one type, and none of them a punch's. The punch spans hold
  // several punches each (3 and 4: 86_01.motions.csv), so their trajectories differ and they may
  // come out as two types (they do at the shipped cut: docs/behaviours.md).
  for (std::size_t i = 0; i < segments.size(); ++i) {
    for (std::size_t j = i + 1; j < segments.size(); ++j) {
      if (labels[i] == "kick" && labels[j] == "kick") CHECK(segments[i].type == segments[j].type);
      if (labels[i] != labels[j]) CHECK(segments[i].type != segments[j].type);
    }
  }
}
