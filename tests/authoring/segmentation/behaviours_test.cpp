// Behaviours (behaviours.h) on a hand-made take with a known answer: waving overhead, reaching
// low, then waving again; three behaviours, the two waves one type, the boundaries where the
// activity switches (refined to within the activity window), and the same take without refinement
// keeps its boundaries at the novelty peaks. A second take punches loosely (each punch to its own
// target), waves, reaches and punches again: with each pair's cut floored at the stretches' own
// repetition scale the two punch stretches are one type, with one cut for the take they are not.
#include "labanseg/authoring/segmentation/behaviours.h"

#include <doctest/doctest.h>

#include <cmath>

#include "arm_tracks_fixture.h"

using namespace labanseg;

namespace {

// 0-8 s waving overhead (1.5 Hz), 8-16 s reaching forward and back low (0.5 Hz), 16-24 s waving.
Vec3f wave_reach_wave(double t) {
  if (t < 8.0 || t >= 16.0) {
    return {-0.6f + 0.25f * static_cast<float>(std::sin(2.0 * M_PI * 1.5 * t)), 0.5f, 0.2f};
  }
  const double u = t - 8.0;
  return {-0.4f, -0.9f, 0.3f + 0.4f * static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * 0.5 * u))};
}

}  // namespace

TEST_CASE("behaviours: wave, reach, wave are three behaviours of two types, split where they switch") {
  const BodyTracks tracks = test::make_arm_tracks(24 * 30, wave_reach_wave);
  const BehaviourSegmentation b = find_behaviours(tracks);
  REQUIRE(b.behaviours.size() == 3u);
  CHECK(b.types == 2);
  CHECK(b.behaviours[0].type == b.behaviours[2].type);
  CHECK(b.behaviours[0].type != b.behaviours[1].type);
  CHECK(b.behaviours[0].start_frame30 == 0);
  CHECK(b.behaviours[2].end_frame30 == 24 * 30 - 1);
  // Within half an activity window of the switch the descriptors mix both activities (and the
  // slow reach's moments spread widely): the boundary lands within that half window.
  const int half_window = BehaviourOptions{}.activity_window_frames / 2 + 3;
  CHECK(std::abs(b.behaviours[1].start_frame30 - 8 * 30) <= half_window);
  CHECK(std::abs(b.behaviours[2].start_frame30 - 16 * 30) <= half_window);
  CHECK(b.novelty.size() == 24u * 30u);

  BehaviourOptions unrefined;
  unrefined.refine_frames = 0;
  const BehaviourSegmentation peaks = find_behaviours(tracks, unrefined);
  REQUIRE(peaks.behaviours.size() == 3u);
  for (std::size_t k = 1; k < 3; ++k) {
    const int at = peaks.behaviours[k].start_frame30;
    // An unrefined boundary is a local maximum of the novelty curve.
    CHECK(peaks.novelty[static_cast<std::size_t>(at)] >= peaks.novelty[static_cast<std::size_t>(at) - 1]);
    CHECK(peaks.novelty[static_cast<std::size_t>(at)] >= peaks.novelty[static_cast<std::size_t>(at) + 1]);
  }
  CHECK(find_behaviours(BodyTracks{}).behaviours.empty());
}

namespace {

// One punch a second from the chest to a target and back (minimum jerk, 0.4 s each way, 0.2 s
// still), each punch to its own target: an activity that repeats itself only loosely.
struct Target {
  float x, y, reach;
};
constexpr Target kPunches[8] = {{-0.2f, 0.3f, 0.5f},   {-0.5f, -0.1f, 0.7f}, {-0.3f, 0.15f, 0.4f},
                                {-0.6f, -0.3f, 0.65f}, {-0.1f, 0.4f, 0.55f}, {-0.4f, 0.0f, 0.45f},
                                {-0.25f, -0.2f, 0.75f}, {-0.55f, 0.25f, 0.6f}};

Vec3f punch(double u, const Target& target) {
  const Vec3f chest{-0.3f, 0.1f, 0.1f};
  const Vec3f hit{target.x, target.y, 0.1f + target.reach};
  const double out = u < 0.4 ? test::min_jerk(u / 0.4) : (u < 0.8 ? 1.0 - test::min_jerk((u - 0.4) / 0.4) : 0.0);
  return chest + (hit - chest) * static_cast<float>(out);
}

// 0-14 s waving overhead, 14-22 s punching at eight targets, 22-36 s reaching low, 36-44 s
// punching at the same targets in the same order, each a little higher and shorter: the same
// loose activity again, no two of its punches alike.
Vec3f wave_punch_reach_punch(double t) {
  if (t < 14.0) return {-0.6f + 0.25f * static_cast<float>(std::sin(2.0 * M_PI * 1.5 * t)), 0.5f, 0.2f};
  if (t >= 22.0 && t < 36.0) {
    const double u = t - 22.0;
    return {-0.4f, -0.9f, 0.3f + 0.4f * static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * 0.5 * u))};
  }
  const bool second = t >= 36.0;
  const double s = t - (second ? 36.0 : 14.0);
  Target target = kPunches[static_cast<int>(s) & 7];
  if (second) target.y += 0.08f, target.reach *= 0.9f;
  return punch(s - std::floor(s), target);
}

}  // namespace

TEST_CASE("behaviours: a loosely repeating activity that comes back keeps its type when each pair's cut is floored") {
  const BodyTracks tracks = test::make_arm_tracks(44 * 30, wave_punch_reach_punch);
  BehaviourOptions one_cut;
  one_cut.pair_scale_floor = false;
  BehaviourOptions floored;
  floored.pair_scale_floor = true;
  const BehaviourSegmentation apart = find_behaviours(tracks, one_cut);
  const BehaviourSegmentation together = find_behaviours(tracks, floored);
  // Floored at the punches' own repetition scale, their cut lets both punch stretches be one
  // type: four behaviours where the activity switches, three types.
  REQUIRE(together.behaviours.size() == 4u);
  CHECK(together.types == 3);
  const int half_window = floored.activity_window_frames / 2 + 3;
  const int switches[3] = {14 * 30, 22 * 30, 36 * 30};
  for (std::size_t k = 1; k < 4; ++k) CHECK(std::abs(together.behaviours[k].start_frame30 - switches[k - 1]) <= half_window);
  CHECK(together.behaviours[1].type == together.behaviours[3].type);
  CHECK(together.behaviours[0].type != together.behaviours[1].type);
  CHECK(together.behaviours[2].type != together.behaviours[1].type);
  CHECK(together.behaviours[0].type != together.behaviours[2].type);
  // One cut for the take is set by the wave and the reach, which repeat themselves exactly: the
  // punch stretches lie farther apart than that (even pieces of one stretch do), so the punches
  // at 18 s and at 40 s are typed apart.
  auto type_at = [](const BehaviourSegmentation& r, int frame30) {
    for (const Behaviour& b : r.behaviours) {
      if (frame30 >= b.start_frame30 && frame30 <= b.end_frame30) return b.type;
    }
    return -1;
  };
  CHECK(type_at(apart, 18 * 30) != type_at(apart, 40 * 30));
  CHECK(apart.types > together.types);
}
