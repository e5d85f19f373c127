#include "labanseg/runtime/boundary_detector.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace labanseg;

TEST_CASE("the band holds every segment 20..100 frames long") {
  const SegmentBand band(750);
  long long expected = 0;
  for (int length = 20; length <= 100; ++length) expected += 750 - length + 1;
  CHECK(band.candidate_count() == expected);
  // The paper's 74,520 segments correspond to 979 frames with this band.
  CHECK(SegmentBand(979).candidate_count() == 74520);
  CHECK(band.contains(0, 19));
  CHECK_FALSE(band.contains(0, 18));
  CHECK_FALSE(band.contains(0, 100));
  CHECK_FALSE(band.contains(700, 750));
  CHECK(std::isnan(band.at(0, 19)));
}

TEST_CASE("gaussian smoothing preserves constants and skips NaN") {
  std::vector<float> in(50, 3.f), out(50);
  in[10] = std::nanf("");
  gaussian_smooth(Span<const float>(in), 2.f, Span<float>(out));
  CHECK(std::isnan(out[10]));
  for (int i : {0, 9, 11, 49}) CHECK(out[static_cast<std::size_t>(i)] == doctest::Approx(3.f));
}

TEST_CASE("minima need a rise after them; sparse scores work") {
  //                       0    1    2    3    4    5    6    7    8
  const std::vector<float> s = {5.f, 2.f, 4.f, 3.9f, 3.8f, 6.f, 1.f, 7.f, 7.f};
  CHECK(significant_minima(Span<const float>(s), 0.f) == std::vector<int>{1, 4, 6});
  // After 1 the score rises by 2 (to 4) before the next minimum; after 4 by 2.2; after 6 by 6.
  CHECK(significant_minima(Span<const float>(s), 2.1f) == std::vector<int>{4, 6});
  std::vector<float> sparse(20, std::nanf(""));
  sparse[2] = 5.f; sparse[7] = 1.f; sparse[12] = 6.f; sparse[15] = 2.f; sparse[19] = 8.f;
  CHECK(significant_minima(Span<const float>(sparse), 0.5f) == std::vector<int>{7, 15});
}

TEST_CASE("segments are found where the band has dark rows and columns") {
  // Truth: motions [10, 49], [50, 109], [110, 169] (30 Hz). Score = distance of a candidate's
  // boundaries from the nearest true boundary: zero on truth, rising away from it.
  const std::vector<int> bounds = {10, 50, 110, 170};
  SegmentBand band(200);
  auto nearest = [&](int f) {
    int d = 1000;
    for (int b : bounds) d = std::min(d, std::abs(f - b));
    return static_cast<float>(d);
  };
  for (int a = 0; a < 200; ++a) {
    for (int b = a + 19; b < std::min(200, a + 100); ++b) band.set(a, b, nearest(a) + nearest(b + 1));
  }
  BoundaryParams params;
  params.sigma_frames = 1.5f;
  params.rise_threshold = 1.f;
  const std::vector<FrameSpan> spans = detect_segments(band, params);
  // Row and column means mix in the scores of neighbouring boundaries, so a boundary may land
  // one frame off the truth; never more here.
  REQUIRE(spans.size() == 3);
  const int truth[3][2] = {{10, 49}, {50, 109}, {110, 169}};
  for (int k = 0; k < 3; ++k) {
    CHECK(std::abs(spans[static_cast<std::size_t>(k)].first - truth[k][0]) <= 1);
    CHECK(std::abs(spans[static_cast<std::size_t>(k)].last - truth[k][1]) <= 1);
  }
}

TEST_CASE("pairing takes the closest end that fits the length range") {
  const SegmentBand band(400);
  const std::vector<FrameSpan> spans = pair_boundaries(band, {0, 100, 300}, {10, 30, 150, 390});
  REQUIRE(spans.size() == 3);
  CHECK(spans[0].first == 0);
  CHECK(spans[0].last == 30);  // 10 is too short
  CHECK(spans[1].first == 100);
  CHECK(spans[1].last == 150);
  CHECK(spans[2].last == 390);  // 91 frames: fits
  CHECK(pair_boundaries(band, {200}, {390}).empty());  // 191 frames: too long
}
