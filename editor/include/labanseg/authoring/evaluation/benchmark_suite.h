// A benchmark suite (issue 19, docs/benchmark.md): named sources, each a set of takes with
// truth, for leave-one-source-out tuning and per-source reports.
//
// File format (JSON, version 1):
//   {"version": 1,
//    "sources": [{"name": "bandai_chains", "description": "...", "tuned": true,
//                 "takes": [{"take": "chains/bow.bvh", "truth": "chains/bow.csv",
//                            "behaviours": "x.behaviours.csv", "roles": "roles.json"}]}]}
// Relative paths are relative to the suite file's folder. "behaviours" and "roles" are
// optional, and so is "truth" in a source that is not tuned; "tuned" (default true) false marks a source that is only reported (behaviour
// truth: scored by boundaries, never part of a tuning objective).
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/evaluation/evaluation.h"

namespace labanseg {

struct SuiteTake {
  std::string take;  // paths as resolved against the suite file's folder
  std::string truth;       // empty = none (only in a source that is not tuned)
  std::string behaviours;  // empty = none
  std::string roles;       // role-map JSON; empty = detected by name
};

struct SuiteSource {
  std::string name;
  std::string description;
  bool tuned = true;
  std::vector<SuiteTake> takes;
};

struct Suite {
  std::string path;
  std::vector<SuiteSource> sources;
  // The source named `name`; throws InputError naming the suite and its sources when absent.
  const SuiteSource& source(const std::string& name) const;
};

// Reads and checks a suite file (InputError with the file and what was expected).
Suite read_suite(const std::string& path);

// A source's takes, loaded (load_eval_take).
struct LoadedSource {
  std::string name;
  std::vector<EvalTake> takes;
  int truth_spans = 0;  // motion-level spans over every take and annotator
};
LoadedSource load_source(const SuiteSource& source);

// Similarity per truth span (Eq. 3 divided by the spans: 1 = every span matched, nothing extra),
// so that a source of 200 spans and one of 13 weigh alike in an objective.
double similarity_per_span(const MatchCounts& counts, int truth_spans);

// The tuning objective over several sources: the mean of each source's similarity per span.
double suite_objective(const SegmentationMethod& method, const MethodParams& params,
                       const std::vector<LoadedSource>& sources, double tolerance_s,
                       const MethodContext& context = {});

}  // namespace labanseg
