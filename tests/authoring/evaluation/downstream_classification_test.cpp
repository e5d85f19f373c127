// Downstream classification (paper 5.2): the backpropagation net learns a separable 3-class
// problem and XOR; overlap labelling (ties, unlabelled spans, gaps); on hand-made relational
// tracks with a known answer the manual spans classify perfectly, shifted segments keep their
// label, a segment in a gap is not scored and a missing segment loses its span; relational
// features on synthetic poses fire exactly where their rule says; on CMU 86_01 the kick spans
// raise the feet more than the punch spans, and the classifier trained on the 13 labelled
// motion spans reproduces them.
#include "labanseg/authoring/evaluation/downstream_classification.h"

#include <doctest/doctest.h>

#include <cmath>

#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

using namespace labanseg;

namespace {

TruthSpan span(double a, double b, const std::string& label) {
  TruthSpan t;
  t.start_s = a;
  t.end_s = b;
  t.start_frame = static_cast<int>(std::lround(a * 30));
  t.end_frame = static_cast<int>(std::lround(b * 30));
  t.label = label;
  return t;
}

Segment seg(int a, int b) {
  Segment s;
  s.start_frame30 = a;
  s.end_frame30 = b;
  return s;
}

int feature_index(const std::string& name) {
  const auto& list = relational_feature_list();
  for (std::size_t k = 0; k < list.size(); ++k)
    if (list[k].name == name) return static_cast<int>(k);
  FAIL("no feature " << name);
  return -1;
}

// A still T-ish pose in body units (sternum origin, left +X, facing +Z), legs included.
RolePose standing_pose() {
  RolePose p;
  p[JointRole::kSternum] = {0, 0, 0};
  p[JointRole::kHead] = {0, 1.2f, 0};
  p[JointRole::kPelvis] = {0, -1.8f, 0};
  p[JointRole::kLeftShoulder] = {0.7f, 0.2f, 0};
  p[JointRole::kRightShoulder] = {-0.7f, 0.2f, 0};
  p[JointRole::kLeftElbow] = {0.8f, -0.8f, 0};
  p[JointRole::kRightElbow] = {-0.8f, -0.8f, 0};
  p[JointRole::kLeftWrist] = {0.85f, -1.8f, 0.1f};
  p[JointRole::kRightWrist] = {-0.85f, -1.8f, 0.1f};
  p[JointRole::kLeftHip] = {0.4f, -1.9f, 0};
  p[JointRole::kRightHip] = {-0.4f, -1.9f, 0};
  p[JointRole::kLeftKnee] = {0.4f, -3.5f, 0};
  p[JointRole::kRightKnee] = {-0.4f, -3.5f, 0};
  p[JointRole::kLeftAnkle] = {0.4f, -5.1f, 0};
  p[JointRole::kRightAnkle] = {-0.4f, -5.1f, 0};
  return p;
}

}  // namespace

TEST_CASE("downstream: backpropagation learns separable classes and XOR") {
  // Three clusters in 2-D.
  Eigen::MatrixXd x(9, 2);
  x << -1, -1, -0.9, -1, -1, -0.8, 1, 1, 0.9, 1, 1, 0.8, -1, 1, -0.9, 1, -1, 0.9;
  const std::vector<int> y = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  const MlpNet net = train_backprop(x, y, 3, {});
  CHECK(net.hidden() == 12);
  const Eigen::MatrixXd out = mlp_forward(net, x);
  for (int i = 0; i < 9; ++i)
    CHECK(effort_winner(out.row(i).eval().data(), 3) == y[static_cast<std::size_t>(i)]);
  // XOR needs the hidden layer.
  Eigen::MatrixXd xo(4, 2);
  xo << -1, -1, -1, 1, 1, -1, 1, 1;
  const std::vector<int> yo = {0, 1, 1, 0};
  DownstreamOptions options;
  options.epochs = 2000;
  const Eigen::MatrixXd oo = mlp_forward(train_backprop(xo, yo, 2, options), xo);
  for (int i = 0; i < 4; ++i)
    CHECK(effort_winner(oo.row(i).eval().data(), 2) == yo[static_cast<std::size_t>(i)]);
  // Deterministic per seed.
  const MlpNet again = train_backprop(x, y, 3, {});
  CHECK(again.w1 == net.w1);
  CHECK_THROWS_AS(train_backprop(Eigen::MatrixXd(0, 2), {}, 3, {}), std::invalid_argument);
  CHECK_THROWS_AS(train_downstream_classifier({}, {}, {}), InputError);
}

TEST_CASE("downstream: overlap labelling") {
  const std::vector<TruthSpan> truth = {span(0, 2, "a"), span(1.5, 4, "b"), span(5, 6, ""),
                                        span(7, 8, "c"), span(8, 9, "d")};
  CHECK(most_overlapping_span(truth, 0.0, 1.0) == 0);
  CHECK(most_overlapping_span(truth, 1.6, 2.4) == 1);   // 0.4 s of a, 0.8 s of b
  CHECK(most_overlapping_span(truth, 5.0, 6.0) == -1);  // only an unlabelled span
  CHECK(most_overlapping_span(truth, 4.2, 4.8) == -1);  // a gap
  CHECK(most_overlapping_span(truth, 7.5, 8.5) == 3);   // tie: the earlier span
}

TEST_CASE("downstream: hand-made relational tracks give the known rates") {
  // Feature 0 holds on frames 0-29 and 60-89 ("a"), feature 1 on 30-59 and 90-119 ("b"),
  // nothing on 120-149 (an unlabelled gap).
  RelationalTracks tracks;
  tracks.frame_count = 150;
  tracks.feature_count = 2;
  tracks.bits.assign(300, 0);
  for (int f = 0; f < 120; ++f) tracks.bits[static_cast<std::size_t>(f * 2 + ((f / 30) % 2))] = 1;
  const std::vector<TruthSpan> truth = {span(0, 29 / 30.0, "a"), span(1, 59 / 30.0, "b"),
                                        span(2, 89 / 30.0, "a"), span(3, 119 / 30.0, "b")};
  std::vector<std::vector<double>> samples;
  std::vector<std::string> labels;
  append_manual_samples(tracks, truth, 30.0, samples, labels);
  REQUIRE(samples.size() == 4);
  CHECK(samples[0] == std::vector<double>{1.0, 0.0});
  CHECK(samples[1] == std::vector<double>{0.0, 1.0});
  const DownstreamClassifier c = train_downstream_classifier(samples, labels, {});
  CHECK(c.classes == std::vector<std::string>{"a", "b"});

  const DownstreamCounts manual = score_downstream(c, tracks, truth, truth_as_segments(truth));
  CHECK(manual.scored == 4);
  CHECK(manual.correct == 4);
  CHECK(manual.spans_recognised == 4);
  CHECK(manual.rate() == 1.0);

  // Segments shifted off the manual boundaries keep their span's label; one in the gap is
  // not scored.
  const std::vector<Segment> shifted = {seg(8, 37), seg(38, 67), seg(68, 84), seg(85, 100),
                                        seg(125, 145)};
  const DownstreamCounts d = score_downstream(c, tracks, truth, shifted);
  CHECK(d.segments == 5);
  CHECK(d.scored == 4);
  // [8,37]: 22 frames of "a" span, features 22/30 a -> a, correct. [38,67]: 22 of b -> b,
  // correct. [68,84]: all a -> a, correct. [85,100]: 5 frames a, 11 b -> span b, features
  // mostly b -> b, correct.
  CHECK(d.correct == 4);
  CHECK(d.spans == 4);
  CHECK(d.spans_recognised == 4);
  // Only the first two segments: spans 3 and 4 have no overlapping segment.
  const DownstreamCounts two = score_downstream(c, tracks, truth, {seg(0, 29), seg(30, 59)});
  CHECK(two.spans_recognised == 2);
  CHECK(two.span_rate() == 0.5);
  // A segment whose frames read as the other class than the span it overlaps: wrong.
  std::vector<TruthSpan> wrong = {span(1, 59 / 30.0, "a")};
  const DownstreamCounts w = score_downstream(c, tracks, wrong, {seg(30, 59)});
  CHECK(w.scored == 1);
  CHECK(w.correct == 0);
}

TEST_CASE("relational features: synthetic poses fire where their rules say") {
  BodyTracks t;
  t.body_scale_m = 0.3f;
  t.legs_mapped = true;
  for (int f = 0; f < 40; ++f) {
    RolePose p = standing_pose();
    if (f >= 10 && f < 20) p[JointRole::kRightWrist] = {-0.7f, 1.6f, 0.2f};  // above head
    if (f >= 20 && f < 30) p[JointRole::kLeftWrist] = {0.7f, 0.2f, 2.5f};    // straight ahead
    if (f >= 30) p[JointRole::kRightAnkle] = {-0.4f, -3.0f, 1.5f};           // kick
    t.body.push_back(p);
    RolePose w = p;  // world = body lifted by 1.6 m worth of units, standing still
    for (Vec3f& v : w.p) v = (v + Vec3f{0, 5.5f, 0}) * 0.3f;
    t.world.push_back(w);
  }
  const RelationalTracks r = relational_tracks(t);
  REQUIRE(r.feature_count == relational_feature_count());
  CHECK(r.feature_count == 33);
  const int above = feature_index("right_hand_above_head");
  const int front = feature_index("left_hand_in_front");
  const int raised = feature_index("right_foot_raised");
  const int over_knee = feature_index("right_foot_above_knee");
  const int ahead = feature_index("right_foot_in_front");
  const int bent = feature_index("right_elbow_bent");
  for (int f = 0; f < 40; ++f) {
    CHECK(r.at(f, above) == (f >= 10 && f < 20 ? 1 : 0));
    CHECK(r.at(f, front) == (f >= 20 && f < 30 ? 1 : 0));
    CHECK(r.at(f, raised) == (f >= 30 ? 1 : 0));
    CHECK(r.at(f, over_knee) == (f >= 30 ? 1 : 0));
    CHECK(r.at(f, ahead) == (f >= 30 ? 1 : 0));
    // Raising the wrist above the head with the elbow left low folds the elbow (< 120 deg).
    CHECK(r.at(f, bent) == (f >= 10 && f < 20 ? 1 : 0));
  }
  // Fast hands: the jumps of the wrist at frames 10 and 20 are fast (> 3 bu/s).
  const int fast = feature_index("right_hand_fast");
  CHECK(r.at(10, fast) == 1);
  CHECK(r.at(5, fast) == 0);
  const std::vector<double> mean = r.mean_over(0, 19);
  CHECK(mean[static_cast<std::size_t>(above)] == doctest::Approx(0.5));
  CHECK(r.mean_over(30, 20) == std::vector<double>(33, 0.0));
  // Without legs the leg features stay 0.
  t.legs_mapped = false;
  const RelationalTracks no_legs = relational_tracks(t);
  CHECK(no_legs.at(35, raised) == 0);
  CHECK(no_legs.at(15, above) == 1);
}

TEST_CASE("downstream: CMU 86_01 motion spans") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const EvalTake t = load_eval_take(test::data_path("cmu86/86_01.amc"),
                                    test::data_path("cmu86/86_01.motions.csv"));
  REQUIRE(t.tracks.legs_mapped);
  const RelationalTracks r = relational_tracks(t.tracks);
  // The feet are raised (and above the other knee) far more during the kicks than during the
  // punches.
  const int over_knee = feature_index("right_foot_above_knee");
  const int over_knee_l = feature_index("left_foot_above_knee");
  double kick = 0, punch = 0;
  int kicks = 0, punches = 0;
  for (const TruthSpan& s : t.truth) {
    const std::vector<double> m = r.mean_over(static_cast<int>(std::lround(s.start_s * 30)),
                                              static_cast<int>(std::lround(s.end_s * 30)));
    const double v =
        m[static_cast<std::size_t>(over_knee)] + m[static_cast<std::size_t>(over_knee_l)];
    if (s.label == "kick") kick += v, ++kicks;
    if (s.label == "punch") punch += v, ++punches;
  }
  REQUIRE(kicks == 3);
  REQUIRE(punches == 2);
  MESSAGE("foot above knee: kick " << kick / kicks << ", punch " << punch / punches);
  CHECK(kick / kicks > 0.1);
  CHECK(kick / kicks > 3 * punch / punches);

  std::vector<std::vector<double>> samples;
  std::vector<std::string> labels;
  append_manual_samples(r, t.truth, t.tracks.fps, samples, labels);
  REQUIRE(samples.size() == 13);
  const DownstreamClassifier c = train_downstream_classifier(samples, labels, {});
  CHECK(c.classes == std::vector<std::string>{"jump", "kick", "move", "punch", "turn"});
  const DownstreamCounts manual = score_downstream(c, r, t.truth, truth_as_segments(t.truth));
  MESSAGE("86_01 manual spans classified: " << manual.correct << "/" << manual.scored);
  CHECK(manual.scored == 13);
  // Turns lie inside moves (they overlap), so a turn span may take the move label by overlap;
  // everything else is learnt.
  CHECK(manual.correct >= 10);
  // A 1.5 s grid of segments: every segment is scored against the span it overlaps most.
  std::vector<Segment> grid;
  for (int a = 0; a + 44 < t.tracks.frame_count(); a += 45) grid.push_back(seg(a, a + 44));
  const DownstreamCounts g = score_downstream(c, r, t.truth, grid, t.tracks.fps);
  CHECK(g.segments == static_cast<int>(grid.size()));
  CHECK(g.scored <= g.segments);
  CHECK(g.scored >= g.segments - 2);  // only the first second of the take is unlabelled
  CHECK(g.correct <= g.scored);
  CHECK(g.correct > g.scored / 2);
}
