// `labanseg tune TAKE... --truth CSV... --method M --out PARAMS.json [--tolerance S]
//  [--max-evaluations N] [--model MODEL] [--threads N] [--params START.json]`: grid descent over the method's granularity
//  parameters on the
// similarity score summed over the takes (paper 5.1; param_tuner.h), written as a params file.
// `labanseg tune --suite FILE [--hold-out NAME | --source NAME] ...` tunes on a benchmark
// suite's sources instead (benchmark_suite.h): the objective is the mean over the sources of
// similarity per truth span, so that every source weighs alike.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "commands.h"
#include "eval_inputs.h"
#include "labanseg/authoring/evaluation/pair_weight_learning.h"
#include "labanseg/authoring/evaluation/param_tuner.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/params_file.h"

namespace labanseg::cli {

namespace {

// --learn-pair-weights: `start` with lma's pair-term weights replaced by a logistic regression
// on the tuning data (pair_weight_learning.h; the length term only when w_length starts
// non-zero), rounded to 0.01 and clamped to the weights'
// range; the weights are then fixed, so the descent tunes the thresholds around them.
MethodParams learn_weights_into(MethodParams start, const std::vector<LoadedSource>& sources,
                                const std::vector<EvalTake>& takes, TuneOptions& options, const MethodContext& context) {
  // TAKE... without --suite: the takes as one source (copied only then).
  const std::vector<LoadedSource> as_source =
      sources.empty() ? std::vector<LoadedSource>{LoadedSource{"takes", takes, 0}} : std::vector<LoadedSource>{};
  const std::vector<LoadedSource>& data = sources.empty() ? as_source : sources;
  // Every term, except the length term when its weight starts at 0 (an ablation of its own).
  PairTermMask use;
  use.fill(true);
  use[static_cast<std::size_t>(PairTerm::kLength)] = start.at("w_length") != 0.0;
  const LearnedPairWeights learned = learn_pair_weights(data, start, use, options.tolerance_s, context);
  std::printf("learned pair weights from %d candidate pairs (%d matching a truth span), bias %.2f:", learned.samples,
              learned.positives, learned.bias);
  for (int t = 0; t < kPairTermCount; ++t) {
    const std::string name = std::string("w_") + pair_term_name(static_cast<PairTerm>(t));
    const double w = std::clamp(std::round(learned.weights[static_cast<std::size_t>(t)] * 100.0) / 100.0, -4.0, 4.0);
    start[name] = w;
    options.fixed.push_back(name);
    std::printf(" %s=%g", name.c_str(), w);
  }
  std::printf("\n");
  return start;
}

}  // namespace

int run_tune(int argc, char** argv) {
  ListArgs lists(argc, argv, 2, {"--truth"});
  const Args args(lists.argc(), lists.argv(), 1, {"--learn-pair-weights"});
  args.allow_only(
      {"--method", "--out", "--tolerance", "--max-evaluations", "--model", "--threads", "--params", "--suite",
       "--hold-out", "--source", "--roles", "--fixed", "--free",
       "--learn-pair-weights"});
  if (!args.has("--method")) throw UsageError{"--method M is required"};
  if (!args.has("--out")) throw UsageError{"--out PARAMS.json is required"};
  const std::vector<std::string> names = parse_method_list(args.value("--method"));
  if (names.size() != 1) throw UsageError{"tune takes one --method at a time"};
  TuneOptions options;
  options.tolerance_s = tolerance_option(args);
  const long long max_eval = args.integer("--max-evaluations", options.max_evaluations);
  if (max_eval < 1 || max_eval > 100000)
    throw UsageError{"--max-evaluations must be in [1, 100000]"};
  options.max_evaluations = static_cast<int>(max_eval);
  // --fixed NAME,...: tuned parameters that stay at their start value; --free NAME,...:
  // parameters not tuned by default that this run tunes.
  for (const auto& [flag, names_out] : {std::pair<const char*, std::vector<std::string>*>{"--fixed", &options.fixed},
                                        std::pair<const char*, std::vector<std::string>*>{"--free", &options.freed}}) {
    if (!args.has(flag)) continue;
    std::stringstream list(args.value(flag));
    for (std::string name; std::getline(list, name, ',');) {
      if (!name.empty()) names_out->push_back(name);
    }
  }

  const std::vector<LoadedSource> sources = suite_sources(args, true);
  if (!sources.empty() && (!args.positional().empty() || lists.has("--truth")))
    throw UsageError{"give TAKE... --truth CSV... or --suite FILE, not both"};
  const std::vector<EvalTake> takes =
      sources.empty() ? load_eval_takes(args.positional(), lists.list("--truth"), {}, args.value("--roles"))
                      : std::vector<EvalTake>{};
  EffortModel model;
  const MethodContext context = method_context(args, names, model);
  const auto method = make_method(names.front());
  const std::vector<ParamSpec> specs = method->params();
  for (const auto& [flag, listed] : {std::pair<const char*, const std::vector<std::string>*>{"--fixed", &options.fixed},
                                     std::pair<const char*, const std::vector<std::string>*>{"--free", &options.freed}}) {
    for (const std::string& name : *listed) {
      if (std::none_of(specs.begin(), specs.end(), [&](const ParamSpec& p) { return p.name == name; }))
        throw UsageError{std::string(flag) + ": method " + method->name() + " has no parameter '" + name + "'"};
    }
  }
  // --params FILE: the descent starts there (and parameters that are not tuned stay there).
  MethodParams start;
  if (args.has("--params")) {
    const ParamsFile given = read_params_file(args.value("--params"));
    if (given.method != method->name()) {
      throw InputError::in_file(args.value("--params"),
                                "holds parameters of method " + given.method + ", not " + method->name());
    }
    start = given.params;
  }
  if (args.flag("--learn-pair-weights")) {
    if (method->name() != "lma") throw UsageError{"--learn-pair-weights is for --method lma"};
    start = learn_weights_into(resolve_params(*method, start), sources, takes, options, context);
  }
  const TuneResult r =
      sources.empty()
          ? tune_method(*method, resolve_params(*method, start), takes, options, context)
          : tune_params(*method, resolve_params(*method, start),
                        [&](const MethodParams& params) {
                          return suite_objective(*method, params, sources, options.tolerance_s, context);
                        },
                        options);

  ParamsFile f;
  f.method = method->name();
  f.params = r.params;
  for (const EvalTake& t : takes) f.tuned_on.push_back(t.path);
  for (const LoadedSource& s : sources) {
    for (const EvalTake& t : s.takes) f.tuned_on.push_back(t.path);
  }
  f.score = r.score;
  write_params_file(args.value("--out"), f);

  if (sources.empty()) {
    std::printf("tuned %s on %zu take(s), tolerance %.2f s: similarity %.1f -> %.1f in %d evaluations\n",
                f.method.c_str(), takes.size(), options.tolerance_s, r.start_score, r.score, r.evaluations);
  } else {
    std::string source_names;
    for (const LoadedSource& s : sources) source_names += (source_names.empty() ? "" : ", ") + s.name;
    std::printf("tuned %s on %zu source(s) (%s), tolerance %.2f s: mean similarity per span %.3f -> %.3f in %d "
                "evaluations\n",
                f.method.c_str(), sources.size(), source_names.c_str(), options.tolerance_s, r.start_score, r.score,
                r.evaluations);
  }
  auto listed = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (const ParamSpec& p : method->params()) {
    const char* note = listed(options.fixed, p.name)                  ? "  (fixed)"
                       : !p.tuned && !listed(options.freed, p.name) ? "  (not tuned)"
                       : !p.tuned                                    ? "  (freed)"
                                                                     : "";
    std::printf("  %-18s %-10g %s%s\n", p.name.c_str(), r.params.at(p.name), p.unit.c_str(), note);
  }
  std::printf("wrote %s\n", args.value("--out").c_str());
  return 0;
}

}  // namespace labanseg::cli
