// Grid descent (paper 5.1) on synthetic takes with known spans, and the params file.
#include <cmath>

#include <doctest/doctest.h>

#include "arm_tracks_fixture.h"
#include "labanseg/authoring/evaluation/param_tuner.h"
#include "labanseg/authoring/evaluation/synthetic_take.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/params_file.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// A take whose truth is back-to-back 1.5 s spans from 0.75 s: the grid floor scores every span
// when (and only when) it has that length and offset.
EvalTake regular_take() {
  EvalTake t;
  t.path = "regular";
  t.tracks = test::make_arm_tracks(601, [](double) { return Vec3f{-0.5f, -1.5f, 0.3f}; });
  for (int k = 0; k < 12; ++k) {
    TruthSpan s;
    s.start_s = 0.75 + 1.5 * k;
    s.end_s = s.start_s + 1.5;
    t.truth.push_back(s);
  }
  return t;
}

}  // namespace

TEST_CASE("tune: the grid floor's descent finds the spans' length and offset") {
  const std::vector<EvalTake> takes{regular_take()};
  const auto grid = make_method("grid");
  const MethodParams start = resolve_params(*grid, {});  // 2 s from 0 s
  TuneOptions options;
  const TuneResult r = tune_method(*grid, start, takes, options);
  CHECK(r.score > r.start_score);
  CHECK(r.score == doctest::Approx(12.0));  // every span matched, nothing unmatched
  // All 12 spans match only when 12 lengths drift by at most the 0.5 s tolerance... and the
  // 13th boundary too: |length - 1.5| <= 0.5 / 12 on either side of a centred offset.
  CHECK(std::abs(r.params.at("length_s") - 1.5) <= 1.0 / 12.0);
  CHECK(r.evaluations <= options.max_evaluations);
  // The reported score is the score of the reported parameters.
  CHECK(score_method(*grid, r.params, takes, 0.5).similarity() == doctest::Approx(r.score));
  // Deterministic: a second run gives the same parameters.
  const TuneResult again = tune_method(*grid, start, takes, options);
  CHECK(again.params == r.params);
  CHECK(again.evaluations == r.evaluations);
}

TEST_CASE("tune: the evaluation budget and untuned parameters are respected") {
  const auto grid = make_method("grid");
  int calls = 0;
  TuneOptions options;
  options.max_evaluations = 5;
  const TuneResult r = tune_params(
      *grid, resolve_params(*grid, {}),
      [&](const MethodParams& p) {
        ++calls;
        return -std::abs(p.at("length_s") - 7.0);  // wants 7 s
      },
      options);
  CHECK(calls == 5);
  CHECK(r.evaluations == 5);
  CHECK(r.params.at("length_s") > 2.0);

  // velocity's `limbs` is not a tuned parameter: it never moves.
  const auto v = make_method("velocity");
  const TuneResult rv = tune_params(*v, resolve_params(*v, {}), [](const MethodParams& p) {
    return p.at("limbs") + p.at("peak_speed");
  });
  CHECK(rv.params.at("limbs") == 2.0);
  CHECK(rv.params.at("peak_speed") == 40.0);  // climbs to its maximum
}

TEST_CASE("tune: the line sweep crosses a plateau the descent cannot see past") {
  // Flat everywhere but a narrow peak at length 6.8 s (0.3 + 13 steps of 0.5): the +-step
  // descent from 2 s sees only ties and stops; the sweep finds the peak.
  const auto grid = make_method("grid");
  auto objective = [](const MethodParams& p) { return std::abs(p.at("length_s") - 6.8) < 1e-6 ? 1.0 : 0.0; };
  TuneOptions descent_only;
  descent_only.line_search = false;
  const MethodParams start = resolve_params(*grid, {{"length_s", 2.0}, {"offset_s", 0.0}});
  const TuneResult local = tune_params(*grid, start, objective, descent_only);
  CHECK(local.score == 0.0);
  CHECK(local.params.at("length_s") == 2.0);
  const TuneResult swept = tune_params(*grid, start, objective);
  CHECK(swept.score == 1.0);
  CHECK(swept.params.at("length_s") == doctest::Approx(6.8));
  CHECK(swept.params.at("offset_s") == 0.0);  // a tie never moves a parameter
}

TEST_CASE("tune: velocity improves its score on the synthetic sample take") {
  SyntheticTake sample = make_synthetic_take();
  EvalTake t;
  t.path = "synthetic";
  t.tracks = make_body_tracks(sample.take, take_roles(sample.take));
  t.take = std::move(sample.take);
  t.truth = sample.spans;
  const std::vector<EvalTake> takes{t};
  const auto v = make_method("velocity");
  // From velocity's defaults before the benchmark chose them (docs/benchmark_start.json).
  const MethodParams start = resolve_params(
      *v, {{"boundary_speed", 1.0}, {"peak_speed", 3.0}, {"smooth_s", 0.1}, {"merge_threshold_s", 0.3}});
  const TuneResult r = tune_method(*v, start, takes);
  MESSAGE("velocity on the synthetic take: " << r.start_score << " -> " << r.score << " in "
                                             << r.evaluations << " evaluations");
  // The scripted motions start and end at rest, so tuned speed thresholds find a quarter of
  // the 22 spans more than those defaults do (measured: -8 -> 11.5).
  CHECK(r.score > r.start_score + 0.25 * static_cast<double>(t.truth.size()));
  CHECK(score_method(*v, r.params, takes, 0.5).similarity() == doctest::Approx(r.score));
}

TEST_CASE("params file: round trip and one-line errors") {
  const std::string dir = test::scratch_dir("params_file");
  ParamsFile f;
  f.method = "velocity";
  f.params = {{"boundary_speed", 1.25}, {"peak_speed", 3.0}};
  f.tuned_on = {"a.bvh", "b.amc"};
  f.score = 12.5;
  write_params_file(dir + "/p.json", f);
  const ParamsFile g = read_params_file(dir + "/p.json");
  CHECK(g.method == f.method);
  CHECK(g.params == f.params);
  CHECK(g.tuned_on == f.tuned_on);
  CHECK(g.score == 12.5);

  CHECK_THROWS_WITH_AS(parse_params_file("{\"method\": \"velocity\", ", "x.json"),
                       doctest::Contains("x.json: byte"), InputError);
  CHECK_THROWS_WITH_AS(parse_params_file("{\"params\": {}}", "x.json"),
                       doctest::Contains("\"method\""), InputError);
  CHECK_THROWS_WITH_AS(
      parse_params_file("{\"method\": \"grid\", \"params\": {\"length_s\": \"2\"}}", "x.json"),
      doctest::Contains("length_s"), InputError);
  CHECK_THROWS_AS(read_params_file(dir + "/missing.json"), InputError);
}
