// The matcher of paper 5.1 (Eq. 3) on hand-made cases with known counts, plus the
// behaviour-boundary and pair-AUC metrics of the evaluation harness.
#include <cmath>

#include <doctest/doctest.h>

#include "labanseg/authoring/evaluation/boundary_metrics.h"
#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/evaluation/pair_auc.h"
#include "labanseg/authoring/segmentation/segment_matching.h"

using namespace labanseg;

namespace {

void check_counts(const MatchResult& r, int tp, int fn, int fp, double score) {
  CHECK(r.counts.matched == tp);
  CHECK(r.counts.unmatched_manual == fn);
  CHECK(r.counts.unmatched_auto == fp);
  CHECK(r.counts.similarity() == doctest::Approx(score));
}

}  // namespace

TEST_CASE("matching: empty sides") {
  check_counts(match_segments({}, {}, 0.5), 0, 0, 0, 0.0);
  check_counts(match_segments({}, {{0, 1}, {1, 2}, {2, 3}}, 0.5), 0, 0, 3, -1.5);
  check_counts(match_segments({{0, 1}, {1, 2}}, {}, 0.5), 0, 2, 0, -1.0);
}

TEST_CASE("matching: both boundaries must be within the tolerance, inclusive at exactly 0.5 s") {
  // 30 Hz frames 45..105 are 1.5..3.5 s; 120 Hz native frames 120..360 are 1.0..3.0 s.
  const std::vector<TimeSpan> manual{{120 / 120.0, 360 / 120.0}};
  check_counts(match_segments(manual, {{45 / 30.0, 105 / 30.0}}, 0.5), 1, 0, 0, 1.0);
  // One native frame further (1/120 s past the tolerance) on either boundary: no match.
  check_counts(match_segments(manual, {{1.0, 3.0 + 0.5 + 1 / 120.0}}, 0.5), 0, 1, 1, -1.0);
  check_counts(match_segments(manual, {{1.0 - 0.5 - 1 / 120.0, 3.0}}, 0.5), 0, 1, 1, -1.0);
  // Start inside, end outside: no match (both boundaries are needed).
  check_counts(match_segments(manual, {{1.0, 3.6}}, 0.5), 0, 1, 1, -1.0);
  // A decimal edge that is not exact in binary: 0.6 - 0.1 rounds below 0.5, 2.7 - 2.2 above.
  check_counts(match_segments({{0.1, 2.2}}, {{0.6, 2.7}}, 0.5), 1, 0, 0, 1.0);
  // A wider tolerance admits what 0.5 s did not.
  check_counts(match_segments(manual, {{1.0, 3.6}}, 0.75), 1, 0, 0, 1.0);
}

TEST_CASE("matching: one segment that could match several takes the closest, one-to-one") {
  // Two automatic segments both within tolerance of one manual span: the closer one matches,
  // the other is a false positive.
  MatchResult r = match_segments({{0.0, 2.0}}, {{0.3, 2.0}, {0.1, 2.1}}, 0.5);
  check_counts(r, 1, 0, 1, 0.5);
  REQUIRE(r.pairs.size() == 1);
  CHECK(r.pairs[0] == std::make_pair(0, 1));

  // Greedy by smallest difference: A1 takes M0 (0.05 s), which leaves A0 to M1 (0.1 s); both match.
  r = match_segments({{0.0, 2.0}, {0.4, 2.4}}, {{0.3, 2.3}, {0.0, 2.05}}, 0.5);
  check_counts(r, 2, 0, 0, 2.0);
  CHECK(r.pairs[0] == std::make_pair(0, 1));
  CHECK(r.pairs[1] == std::make_pair(1, 0));

  // Two identical manual spans (two marks of one motion by one annotator) and one segment:
  // one match, one manual span left over.
  check_counts(match_segments({{1.0, 2.0}, {1.0, 2.0}}, {{1.0, 2.0}}, 0.5), 1, 1, 0, 0.5);
}

TEST_CASE("matching: ties") {
  // Equal larger difference (0.25 s): the smaller sum wins.
  MatchResult r = match_segments({{1.0, 3.0}}, {{1.25, 3.25}, {1.25, 3.0}}, 0.5);
  REQUIRE(r.pairs.size() == 1);
  CHECK(r.pairs[0] == std::make_pair(0, 1));
  // Equal larger difference and equal sum: the lower automatic index wins.
  r = match_segments({{1.0, 3.0}}, {{0.75, 3.25}, {1.25, 2.75}}, 0.5);
  REQUIRE(r.pairs.size() == 1);
  CHECK(r.pairs[0] == std::make_pair(0, 0));
  check_counts(r, 1, 0, 1, 0.5);
  // Two manual spans exactly as close to one segment: the lower manual index wins.
  r = match_segments({{0.75, 3.25}, {1.25, 2.75}}, {{1.0, 3.0}}, 0.5);
  REQUIRE(r.pairs.size() == 1);
  CHECK(r.pairs[0] == std::make_pair(0, 0));
  check_counts(r, 1, 1, 0, 0.5);
}

TEST_CASE("matching: the score sums over annotators, each matched separately") {
  std::vector<TruthSpan> truth(3);
  truth[0] = {1.0, 2.0, 0, 0, "a", "ann1", ""};
  truth[1] = {1.1, 2.1, 0, 0, "a", "ann2", ""};
  truth[2] = {5.0, 6.0, 0, 0, "b", "ann2", ""};
  CHECK(spans_by_annotator(truth).size() == 2);
  // One segment at 1.0-2.0 s (30..60 at 30 Hz) matches one span of each annotator.
  const MatchCounts c = score_segments({Segment{30, 60}}, truth, 0.5);
  CHECK(c.matched == 2);
  CHECK(c.unmatched_manual == 1);
  CHECK(c.unmatched_auto == 0);
  CHECK(c.similarity() == doctest::Approx(1.5));
  // Per annotator: ann1 TP1; ann2 TP1 FN1. A second, unmatched segment is a false positive
  // for each annotator.
  const MatchCounts c2 = score_segments({Segment{30, 60}, Segment{300, 330}}, truth, 0.5);
  CHECK(c2.unmatched_auto == 2);
  CHECK(c2.similarity() == doctest::Approx(2 - 0.5 * (1 + 2)));
}

TEST_CASE("behaviour boundaries: recall and precision within the tolerance") {
  // Three behaviours of a 30 s take: 0-10, 10.01-20, 20.01-30. Interior boundaries: ~10, ~20
  // (the take's own ends are dropped).
  const std::vector<TimeSpan> truth{{0.0, 10.0}, {10.01, 20.0}, {20.01, 30.0}};
  const std::vector<double> tb = span_boundaries(truth, 30.0, 0.5);
  REQUIRE(tb.size() == 2);
  CHECK(tb[0] == doctest::Approx(10.005));
  CHECK(tb[1] == doctest::Approx(20.005));
  // Detected: in-line segments 0-3, 3-9.6, 9.6-14, 14-29.9 -> boundaries 3, 9.6, 14 (29.9 is
  // within the tolerance of the end and dropped).
  const std::vector<double> db =
      span_boundaries({{0, 3}, {3, 9.6}, {9.6, 14}, {14, 29.9}}, 30.0, 0.5);
  REQUIRE(db.size() == 3);
  const BoundaryCounts c = score_boundaries(tb, db, 0.5);
  CHECK(c.truth_recalled == 1);  // 10 (by 9.6); 20 has nothing within 0.5 s
  CHECK(c.recall() == doctest::Approx(0.5));
  CHECK(c.detected_near_truth == 1);
  CHECK(c.precision() == doctest::Approx(1.0 / 3.0));
  // Nothing detected: recall 0, precision 0 (no denominator).
  const BoundaryCounts none = score_boundaries(tb, {}, 0.5);
  CHECK(none.recall() == 0.0);
  CHECK(none.precision() == 0.0);
}

TEST_CASE("pair AUC: Mann-Whitney with ties counting half") {
  CHECK(roc_auc({1, 2, 3, 4}, {0, 0, 1, 1}) == doctest::Approx(1.0));
  CHECK(roc_auc({1, 2, 3, 4}, {1, 1, 0, 0}) == doctest::Approx(0.0));
  CHECK(roc_auc({5, 5, 5, 5}, {1, 0, 1, 0}) == doctest::Approx(0.5));
  // Positives 2 and 3 against negatives 1 and 3: 2 beats 1, loses to 3; 3 beats 1, ties 3:
  // 1 + 0 + 1 + 0.5 = 2.5 of 4.
  CHECK(roc_auc({2, 3, 1, 3}, {1, 1, 0, 0}) == doctest::Approx(2.5 / 4.0));
  CHECK(std::isnan(roc_auc({1, 2}, {1, 1})));
  CHECK(std::isnan(roc_auc({}, {})));
}
