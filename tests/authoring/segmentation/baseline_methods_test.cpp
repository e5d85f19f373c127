// Each baseline on a hand-built take where its own rule has a known answer, the floors'
// determinism, and the registry's parameter checks.
#include <cmath>

#include <doctest/doctest.h>

#include "arm_tracks_fixture.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/segmentation.h"

using namespace labanseg;
using labanseg::test::make_arm_tracks;
using labanseg::test::min_jerk;

namespace {

const Vec3f kRest{-0.5f, -1.5f, 0.3f};
const Vec3f kReach{-0.5f, -0.3f, 0.9f};  // 1.34 body units from kRest

Vec3f lerp(Vec3f a, Vec3f b, double u) {
  return a + (b - a) * static_cast<float>(u);
}

// Strokes between kRest and kReach (alternating, each 1 s, minimum jerk) starting at
// `starts` (seconds), with a faint sway so that no pause is perfectly still.
BodyTracks stroke_take(const std::vector<double>& starts, double duration_s) {
  return make_arm_tracks(static_cast<int>(duration_s * 30.0) + 1, [starts](double t) {
    Vec3f from = kRest, to = kReach;
    Vec3f w = kRest;
    for (double s : starts) {
      if (t >= s) w = lerp(from, to, min_jerk(t - s));
      std::swap(from, to);
    }
    w.x += static_cast<float>(0.002 * std::sin(2.0 * M_PI * 0.7 * t));
    return w;
  });
}

std::vector<Segment> run(const std::string& name, const BodyTracks& tracks,
                         const MethodParams& overrides) {
  const auto method = make_method(name);
  REQUIRE(method != nullptr);
  const SegmentationInput input{nullptr, &tracks};
  return method->segment(input, resolve_params(*method, overrides));
}

}  // namespace

TEST_CASE("velocity: boundaries at the still pauses between speed bumps") {
  // Strokes at 1.0-2.0, 2.6-3.6 and 4.2-5.2 s; pauses between them.
  const BodyTracks tracks = stroke_take({1.0, 2.6, 4.2}, 6.7);
  const std::vector<Segment> segs =
      run("velocity", tracks, {{"boundary_speed", 0.3}, {"peak_speed", 1.0}});
  REQUIRE(segs.size() == 3);
  // Pause k spans frames [pause_lo[k], pause_hi[k]].
  const int pause_lo[] = {0, 60, 108, 156};
  const int pause_hi[] = {30, 78, 126, 201};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    CHECK(segs[k].limb == "both");  // both arms agree (the left mirrors the right)
    CHECK(segs[k].start_frame30 >= pause_lo[k]);
    CHECK(segs[k].start_frame30 <= pause_hi[k]);
    CHECK(segs[k].end_frame30 >= pause_lo[k + 1]);
    CHECK(segs[k].end_frame30 <= pause_hi[k + 1]);
  }
  // The peak threshold keeps the sway out, and above the strokes' peak (1.875 * 1.34 / 1 s
  // = 2.5 body units/s) nothing is left.
  CHECK(run("velocity", tracks, {{"boundary_speed", 0.3}, {"peak_speed", 2.6}}).empty());
  // A boundary threshold below the pauses' speed leaves no boundaries at all.
  CHECK(run("velocity", tracks, {{"boundary_speed", 0.0}, {"peak_speed", 1.0}}).empty());
}

TEST_CASE("velocity: candidate pairs are pairs of speed minima scored by depth") {
  const BodyTracks tracks = stroke_take({1.0, 2.6, 4.2}, 6.7);
  const auto method = make_method("velocity");
  const SegmentationInput input{nullptr, &tracks};
  const std::vector<ScoredPair> pairs = method->candidate_pairs(input, resolve_params(*method, {}));
  REQUIRE(pairs.size() > 3);
  // A pair spanning one whole stroke scores higher than one inside a pause.
  double best_pause = -1.0, best_stroke = -1.0;
  for (const ScoredPair& p : pairs) {
    CHECK(p.end_frame30 > p.start_frame30);
    if (p.end_frame30 <= 30) best_pause = std::max(best_pause, p.score);
    if (p.start_frame30 <= 30 && p.end_frame30 >= 60 && p.end_frame30 <= 78)
      best_stroke = std::max(best_stroke, p.score);
  }
  CHECK(best_stroke > 2.0);
  CHECK(best_pause < 0.1);
}

TEST_CASE("kcs: in-line segments end at the displacement peaks of the swings") {
  // Six back-to-back 1 s swings between two extremes: the limb centroid is furthest from where
  // a swing began at the swing's end, frames 30, 60, ... 180.
  const BodyTracks tracks = stroke_take({0.0, 1.0, 2.0, 3.0, 4.0, 5.0}, 6.0);
  // min_swing 0.5 body units (the shipped 2.0 asks for wider swings than these).
  const std::vector<Segment> segs = run("kcs", tracks, {{"min_swing", 0.5}});
  REQUIRE(segs.size() == 6);
  for (int k = 0; k < 6; ++k) {
    CAPTURE(k);
    CHECK(std::abs(segs[k].start_frame30 - 30 * k) <= 1);
    CHECK(std::abs(segs[k].end_frame30 - 30 * (k + 1)) <= 1);
    if (k > 0) CHECK(segs[k].start_frame30 == segs[k - 1].end_frame30);  // in-line
  }
  // Swings shorter than min_swing (the centroid moves 0.67 body units) end nothing; with
  // every start failing the cap, no segment is produced.
  CHECK(run("kcs", tracks, {{"min_swing", 1.0}}).empty());
}

TEST_CASE("kcs: no peak within the cap moves the start on, so segments need not chain") {
  // Still for 3 s, then one swing: starts in the still part find no peak of 0.5 within the
  // 1 s cap until the start is within reach of the swing's end.
  const BodyTracks tracks = stroke_take({3.0}, 4.5);
  const std::vector<Segment> segs = run("kcs", tracks, {{"max_length_s", 1.5}, {"min_swing", 0.5}});
  REQUIRE(!segs.empty());
  CHECK(segs.front().start_frame30 > 30);
  CHECK(std::abs(segs.front().end_frame30 - 120) <= 1);
}

TEST_CASE("pca: a cut near the switch between two motion subspaces") {
  // 0-4 s: the wrist (and elbow) oscillate along x; 4-8 s: along y. A faint z wobble runs
  // throughout so the projection error grows steadily inside each behaviour.
  const BodyTracks tracks = make_arm_tracks(240, [](double t) {
    Vec3f w = kRest;
    const double osc = 0.4 * std::sin(2.0 * M_PI * t);
    if (t < 4.0) {
      w.x += static_cast<float>(osc);
    } else {
      w.y += static_cast<float>(osc);
    }
    w.z += static_cast<float>(0.03 * std::sin(2.0 * M_PI * 0.37 * t));
    return w;
  });
  const std::vector<Segment> segs = run("pca", tracks, {});
  REQUIRE(segs.size() == 2);
  CHECK(segs[0].start_frame30 == 0);
  CHECK(segs[0].end_frame30 >= 120);
  CHECK(segs[0].end_frame30 <= 130);
  CHECK(segs[1].start_frame30 == segs[0].end_frame30);
  CHECK(segs[1].end_frame30 == 239);
}

TEST_CASE("pca: one behaviour gives no cut") {
  const BodyTracks tracks = make_arm_tracks(240, [](double t) {
    Vec3f w = kRest;
    w.x += static_cast<float>(0.4 * std::sin(2.0 * M_PI * t));
    w.z += static_cast<float>(0.03 * std::sin(2.0 * M_PI * 0.37 * t));
    return w;
  });
  const std::vector<Segment> segs = run("pca", tracks, {});
  REQUIRE(segs.size() == 1);
  CHECK(segs[0].start_frame30 == 0);
  CHECK(segs[0].end_frame30 == 239);
}

TEST_CASE("grid: back-to-back segments of the tuned length from the tuned offset") {
  const BodyTracks tracks = stroke_take({1.0}, 10.0);  // 301 frames
  const std::vector<Segment> segs = run("grid", tracks, {{"length_s", 2.0}, {"offset_s", 0.5}});
  REQUIRE(segs.size() == 4);
  const int expected[][2] = {{15, 75}, {75, 135}, {135, 195}, {195, 255}};
  for (int k = 0; k < 4; ++k) {
    CHECK(segs[k].start_frame30 == expected[k][0]);
    CHECK(segs[k].end_frame30 == expected[k][1]);
  }
  // Its candidate pairs are its segments with one constant score.
  const auto grid = make_method("grid");
  const SegmentationInput input{nullptr, &tracks};
  const std::vector<ScoredPair> pairs = grid->candidate_pairs(input, resolve_params(*grid, {}));
  REQUIRE(!pairs.empty());
  for (const ScoredPair& p : pairs) CHECK(p.score == pairs.front().score);
}

TEST_CASE("random: the same seed gives the same segments, between speed minima") {
  const BodyTracks tracks = stroke_take({1.0, 2.6, 4.2, 6.0, 7.5}, 12.0);
  const MethodParams a{{"seed", 7.0}, {"keep_fraction", 0.5}};
  const std::vector<Segment> first = run("random", tracks, a);
  const std::vector<Segment> again = run("random", tracks, a);
  REQUIRE(!first.empty());
  REQUIRE(first.size() == again.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    CHECK(first[k].start_frame30 == again[k].start_frame30);
    CHECK(first[k].end_frame30 == again[k].end_frame30);
  }
  // Some other seed draws other minima.
  bool differs = false;
  for (double seed = 8.0; seed < 16.0 && !differs; seed += 1.0) {
    const std::vector<Segment> other =
        run("random", tracks, {{"seed", seed}, {"keep_fraction", 0.5}});
    differs = other.size() != first.size();
    for (std::size_t k = 0; !differs && k < other.size(); ++k) {
      differs = other[k].start_frame30 != first[k].start_frame30;
    }
  }
  CHECK(differs);
  // Keeping every minimum gives more segments than keeping a few.
  CHECK(run("random", tracks, {{"keep_fraction", 1.0}}).size() >
        run("random", tracks, {{"keep_fraction", 0.1}}).size());
}

TEST_CASE("registry: every method resolves its defaults and rejects bad parameters") {
  CHECK(make_method("no-such-method") == nullptr);
  for (const std::string& name : method_names()) {
    CAPTURE(name);
    const auto m = make_method(name);
    REQUIRE(m != nullptr);
    CHECK(m->name() == name);
    CHECK(!m->description().empty());
    for (const ParamSpec& p : m->params()) {
      CHECK(p.default_value >= p.min_value);
      CHECK(p.default_value <= p.max_value);
      CHECK(!p.help.empty());
    }
    CHECK_THROWS_AS(resolve_params(*m, {{"no_such_param", 1.0}}), InputError);
  }
  const auto v = make_method("velocity");
  CHECK_THROWS_AS(resolve_params(*v, {{"peak_speed", -1.0}}), InputError);
  CHECK(resolve_params(*v, {{"peak_speed", 2.0}}).at("peak_speed") == 2.0);
  // Whole-body limbs need legs; these tracks have none.
  const BodyTracks tracks = stroke_take({1.0}, 3.0);
  const SegmentationInput input{nullptr, &tracks};
  CHECK_THROWS_AS(v->segment(input, resolve_params(*v, {{"limbs", 4.0}})), InputError);
  CHECK_THROWS_AS(v->segment(input, resolve_params(*v, {{"limbs", 3.0}})), InputError);
  // No tracks at all is an error, not a crash.
  CHECK_THROWS_AS(v->segment(SegmentationInput{}, resolve_params(*v, {})), InputError);
}
