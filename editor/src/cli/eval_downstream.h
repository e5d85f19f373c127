// `labanseg eval --downstream`: the paper's Table 4 (5.2) for the methods being evaluated —
// a relational-feature classifier trained on the labelled manual spans of the takes, applied
// to each method's segments (downstream_classification.h).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/evaluation/downstream_classification.h"
#include "labanseg/authoring/evaluation/evaluation.h"

namespace labanseg::cli {

struct DownstreamReport {
  bool trained = false;
  std::string note;  // why nothing was trained (no labels), empty otherwise
  std::vector<std::string> classes;
  int training_spans = 0;
  std::vector<std::string> columns;                     // "manual", then every method
  std::vector<DownstreamCounts> total;                  // per column, over every take
  std::vector<std::vector<DownstreamCounts>> per_take;  // [column][take]
};

// Trains on every take's labelled spans and scores the manual spans themselves and each of
// `methods` (run again on every take with `params[i]`).
DownstreamReport run_downstream(const std::vector<EvalTake>& takes,
                                const std::vector<std::string>& methods,
                                const std::vector<MethodParams>& params,
                                const MethodContext& context);

// The Table 4 layout on stdout: one row per take, "All takes", then the counts.
void print_downstream(const DownstreamReport& report, const std::vector<EvalTake>& takes);
// Markdown rows "| # | name | rule |" of relational_feature_list() (`eval --list-features`).
void print_relational_feature_table();
nlohmann::json downstream_json(const DownstreamReport& report, const std::vector<EvalTake>& takes);

}  // namespace labanseg::cli
