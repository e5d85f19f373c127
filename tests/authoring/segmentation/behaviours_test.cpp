// Behaviours (behaviours.h) on a hand-made take with a known answer: waving overhead, reaching
// low, then waving again; three behaviours, the two waves one type, the boundaries where the
// activity switches (refined to within the activity window), and the same take without refinement
// keeps its boundaries at the novelty peaks.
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
