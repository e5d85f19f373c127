// Merging per-limb segmentations (paper 4.2, Fig. 6): close segments average, others stay.
#include <doctest/doctest.h>

#include "labanseg/authoring/segmentation/segment_merge.h"

using namespace labanseg;

namespace {

Segment seg(int a, int b, const char* limb, double confidence = 0.5) {
  Segment s;
  s.start_frame30 = a;
  s.end_frame30 = b;
  s.limb = limb;
  s.confidence = confidence;
  return s;
}

}  // namespace

TEST_CASE("merge: segments of two arms within the threshold become their average") {
  const std::vector<Segment> right{seg(10, 40, "right_arm", 0.2), seg(100, 150, "right_arm")};
  const std::vector<Segment> left{seg(13, 44, "left_arm", 0.6), seg(200, 230, "left_arm")};
  const std::vector<Segment> m = merge_limb_segments({right, left}, 0.2);  // 6 frames
  REQUIRE(m.size() == 3);
  CHECK(m[0].start_frame30 == 12);  // (10 + 13) / 2 = 11.5 -> 12
  CHECK(m[0].end_frame30 == 42);
  CHECK(m[0].limb == "both");
  CHECK(m[0].confidence == doctest::Approx(0.4));
  CHECK(m[1].start_frame30 == 100);
  CHECK(m[1].limb == "right_arm");
  CHECK(m[2].start_frame30 == 200);
  CHECK(m[2].limb == "left_arm");
}

TEST_CASE("merge: the threshold is inclusive, and one boundary too far keeps both") {
  // 6 frames = 0.2 s exactly: merged.
  CHECK(merge_limb_segments({{seg(0, 30, "right_arm")}, {seg(6, 36, "left_arm")}}, 0.2).size() ==
        1);
  // Start 7 frames apart: kept apart.
  CHECK(merge_limb_segments({{seg(0, 30, "right_arm")}, {seg(7, 30, "left_arm")}}, 0.2).size() ==
        2);
  // A zero threshold merges only identical segments.
  CHECK(merge_limb_segments({{seg(0, 30, "right_arm")}, {seg(0, 30, "left_arm")}}, 0.0).size() ==
        1);
}

TEST_CASE("merge: each segment merges with at most one other, the closest") {
  // Left has two candidates for right's segment; the closer (1 frame) merges, the other stays.
  const std::vector<Segment> m = merge_limb_segments(
      {{seg(30, 60, "right_arm")}, {seg(34, 64, "left_arm"), seg(31, 61, "left_arm")}}, 0.2);
  REQUIRE(m.size() == 2);
  CHECK(m[0].start_frame30 == 31);  // (30 + 31) / 2 = 30.5 -> 31
  CHECK(m[0].limb == "both");
  CHECK(m[1].start_frame30 == 34);
  CHECK(m[1].limb == "left_arm");
}

TEST_CASE("merge: four limbs fold in order, weighting by limbs already merged") {
  const std::vector<Segment> m = merge_limb_segments({{seg(0, 30, "right_arm")},
                                                      {seg(0, 30, "left_arm")},
                                                      {seg(0, 30, "right_leg")},
                                                      {seg(8, 38, "left_leg")}},
                                                     0.5);
  REQUIRE(m.size() == 1);
  CHECK(m[0].start_frame30 == 2);  // (0 * 3 + 8) / 4
  CHECK(m[0].end_frame30 == 32);
}

TEST_CASE("merge: empty limbs and a single limb") {
  CHECK(merge_limb_segments({}, 0.3).empty());
  CHECK(merge_limb_segments({{}, {}}, 0.3).empty());
  const std::vector<Segment> m = merge_limb_segments({{}, {seg(5, 9, "left_arm")}}, 0.3);
  REQUIRE(m.size() == 1);
  CHECK(m[0].limb == "left_arm");
}
