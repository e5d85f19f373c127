// The evaluation harness on real takes (CMU 86_01 with its motion and behaviour truth, CMU
// 13_29 with its behaviour truth): every method runs, the counts are consistent with the
// truth, and the segments lie inside the take.
#include <cmath>

#include <doctest/doctest.h>

#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

using namespace labanseg;

TEST_CASE("evaluation: every method on CMU 86_01 against its motion and behaviour truth") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::vector<EvalTake> takes{load_eval_take(test::data_path("cmu86/86_01.amc"),
                                                   test::data_path("cmu86/86_01.motions.csv"),
                                                   test::data_path("cmu86/86_01.behaviours.csv"))};
  const EvalTake& t = takes.front();
  REQUIRE(t.truth.size() == 13);
  REQUIRE(t.behaviours.size() == 7);
  CHECK(t.truth.front().start_s == doctest::Approx(27.0 / 120.0));  // "move,28,484": 1-based
  CHECK(t.tracks.frame_count() == doctest::Approx(4579 / 4.0).epsilon(0.01));

  for (const std::string name : {"velocity", "kcs", "pca", "grid", "random"}) {
    CAPTURE(name);
    const auto method = make_method(name);
    // kcs and random at their values before the benchmark tuned them (docs/benchmark_start.json):
    // tuned on all sources they propose next to nothing on 86_01, and this test reads segments.
    const MethodParams params =
        resolve_params(*method, name == std::string("kcs")      ? MethodParams{{"min_swing", 0.5}}
                                : name == std::string("random") ? MethodParams{{"keep_fraction", 0.3}}
                                                                : MethodParams{});
    const MethodEvaluation ev = evaluate_method(*method, params, takes, 0.5);
    CHECK(ev.counts.matched + ev.counts.unmatched_manual == 13);
    CHECK(ev.counts.matched + ev.counts.unmatched_auto == ev.segments);
    CHECK(ev.segments > 0);  // every method finds something in 38 s of motion
    // Six interior behaviour boundaries (the seventh behaviour ends with the take).
    CHECK(ev.behaviour.truth_boundaries == 6);
    CHECK(ev.behaviour.recall() >= 0.0);
    CHECK(ev.behaviour.recall() <= 1.0);
    const SegmentationInput input{&t.take, &t.tracks};
    int previous_start = -1;
    for (const Segment& s : method->segment(input, params)) {
      CHECK(s.start_frame30 >= 0);
      CHECK(s.end_frame30 > s.start_frame30);
      CHECK(s.end_frame30 < t.tracks.frame_count());
      CHECK(s.start_frame30 >= previous_start);
      CHECK(std::isfinite(s.confidence));
      previous_start = s.start_frame30;
    }
  }
}

TEST_CASE("evaluation: CMU 13_29 behaviour truth loads and scores by boundaries") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string truth = test::data_path("cmu13/13_29.behaviours.csv");
  const std::vector<EvalTake> takes{
      load_eval_take(test::data_path("cmu13/13_29.amc"), truth, truth)};
  REQUIRE(takes.front().behaviours.size() == 6);
  const auto grid = make_method("grid");
  const MethodEvaluation ev = evaluate_method(*grid, resolve_params(*grid, {}), takes, 0.5);
  // Behaviours start at frame 13 (0.1 s, within the tolerance of the take's start) and the
  // last ends with the take: five interior boundaries.
  CHECK(ev.behaviour.truth_boundaries == 5);
  // A 2 s grid puts a boundary within 0.5 s of a given time with chance 1/2 (measured 5/5).
  CHECK(ev.behaviour.truth_recalled >= 2);
}

TEST_CASE("evaluation: a missing truth file is an InputError naming it") {
  LABANSEG_REQUIRE_SHARED_DATA();
  CHECK_THROWS_WITH_AS(load_eval_take(test::data_path("cmu86/86_01.amc"), "/nonexistent/truth.csv"),
                       doctest::Contains("/nonexistent/truth.csv"), InputError);
}
