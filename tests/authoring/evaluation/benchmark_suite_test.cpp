// Benchmark suites (benchmark_suite.h): the file format's errors name the file and the JSON
// place, paths resolve against the suite's folder, and the objective is the mean over sources of
// similarity per truth span, checked against score_method on real takes (CMU 86_01) and the
// synthetic sample.
#include <fstream>

#include <doctest/doctest.h>

#include "labanseg/authoring/evaluation/benchmark_suite.h"
#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::string write_suite(const std::string& folder, const std::string& text) {
  const std::string path = folder + "/suite.json";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_suite(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("benchmark suite: bad files are one-line errors naming the file and the place") {
  const std::string dir = test::scratch_dir("benchmark_suite_errors");
  const std::string path = write_suite(dir, "[1, 2]");
  CHECK(error_of(path).find(path + ": expected a JSON object") == 0);
  write_suite(dir, R"({"version": 2, "sources": []})");
  CHECK(error_of(path).find("expected \"version\": 1") != std::string::npos);
  write_suite(dir, R"({"version": 1, "sources": [{"name": "a", "takes": []}]})");
  CHECK(error_of(path).find("/sources/0: expected a non-empty array \"takes\"") != std::string::npos);
  write_suite(dir, R"({"version": 1, "sources": [{"name": "a", "takes": [{"take": "x.bvh"}]}]})");
  CHECK(error_of(path).find("/sources/0/takes/0: expected \"truth\"") != std::string::npos);
  write_suite(dir, R"({"version": 1, "sources": [{"name": "a", "takes": [{"take": "x.bvh", "behaviours": "b.csv"}]}]})");
  CHECK(error_of(path).find("a take of a tuned source needs \"truth\"") != std::string::npos);
  write_suite(dir, R"({"version": 1, "sources": [{"name": "a", "takes": [{"take": "x", "truth": "t"}]},
                                                 {"name": "a", "takes": [{"take": "y", "truth": "u"}]}]})");
  CHECK(error_of(path).find("/sources/1: a second source named 'a'") != std::string::npos);
  write_suite(dir, R"({"version": 1, "sources": [{"name": "a", "tuned": "yes", "takes": [{"take": "x", "truth": "t"}]}]})");
  CHECK(error_of(path).find("/sources/0/tuned: expected true or false") != std::string::npos);
  for (const std::string& e : {error_of(path)}) CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("benchmark suite: paths resolve against the suite's folder; unknown sources are named") {
  const std::string dir = test::scratch_dir("benchmark_suite_paths");
  const std::string path = write_suite(dir, R"({"version": 1, "sources": [
      {"name": "one", "description": "d", "takes": [{"take": "a.bvh", "truth": "a.csv", "roles": "/abs/r.json"}]},
      {"name": "behaviours", "tuned": false, "takes": [{"take": "b.amc", "behaviours": "b.csv"}]}]})");
  const Suite suite = read_suite(path);
  REQUIRE(suite.sources.size() == 2);
  CHECK(suite.sources[0].takes[0].take == dir + "/a.bvh");
  CHECK(suite.sources[0].takes[0].roles == "/abs/r.json");
  CHECK(suite.sources[0].tuned);
  CHECK_FALSE(suite.sources[1].tuned);
  CHECK(suite.sources[1].takes[0].truth.empty());
  CHECK(&suite.source("behaviours") == &suite.sources[1]);
  CHECK_THROWS_WITH_AS(suite.source("nope"), doctest::Contains("no source named 'nope' (sources: one, behaviours)"),
                       InputError);
}

TEST_CASE("benchmark suite: the objective is the mean similarity per span of the sources (86_01, sample)") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string dir = test::scratch_dir("benchmark_suite_objective");
  const std::string path = write_suite(dir, R"({"version": 1, "sources": [
      {"name": "cmu86", "takes": [{"take": ")" + test::data_path("cmu86/86_01.amc") + R"(", "truth": ")" +
                                               test::data_path("cmu86/86_01.motions.csv") + R"("}]},
      {"name": "synthetic", "takes": [{"take": ")" + test::source_path("assets/takes/sample.bvh") +
                                               R"(", "truth": ")" + test::source_path("assets/takes/sample.truth.csv") +
                                               R"("}]}]})");
  const Suite suite = read_suite(path);
  std::vector<LoadedSource> sources;
  for (const SuiteSource& s : suite.sources) sources.push_back(load_source(s));
  CHECK(sources[0].truth_spans == 13);
  CHECK(sources[1].truth_spans == static_cast<int>(sources[1].takes[0].truth.size()));
  const auto method = make_method("velocity");
  const MethodParams params = resolve_params(*method, {});
  double expected = 0.0;
  for (const LoadedSource& s : sources) {
    const MatchCounts c = score_method(*method, params, s.takes, 0.5);
    CHECK(c.matched + c.unmatched_manual == s.truth_spans);
    expected += c.similarity() / s.truth_spans / 2.0;
  }
  CHECK(suite_objective(*method, params, sources, 0.5) == doctest::Approx(expected));
  CHECK(similarity_per_span(MatchCounts{}, 0) == 0.0);
}
