// `labanseg eval TAKE... --truth CSV... [--behaviours CSV...] [--method all|M,...]
//  [--params FILE...] [--tolerance S] [--model MODEL] [--threads N] [--json] [--chart FILE.png]
//  [--downstream]`: every method side by side
// in the layout of the paper's Table 3, behaviour-level boundary recall/precision and the
// pair-AUC diagnostic (DESIGN.md "Evaluation"); with --downstream also the paper's Table 4
// (eval_downstream.h).
// `labanseg eval --suite FILE [--source NAME] ...` takes a benchmark suite's takes instead
// (benchmark_suite.h): that source's, or every source's; the JSON then names each take's source.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "eval_downstream.h"
#include "eval_inputs.h"
#include "labanseg/authoring/picture/score_chart.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/motion_types.h"
#include "labanseg/authoring/segmentation/params_file.h"

namespace labanseg::cli {

namespace {

struct Run {
  MethodEvaluation ev;
  std::string params_source;  // "defaults" or the params file
};

std::string params_text(const MethodParams& params) {
  std::string s;
  char buf[64];
  for (const auto& [name, value] : params) {
    std::snprintf(buf, sizeof buf, "%g", value);
    s += (s.empty() ? "" : " ") + name + "=" + buf;
  }
  return s;
}

void print_row(const char* label, const std::vector<Run>& runs,
               const std::function<std::string(const Run&)>& cell) {
  std::printf("%-30s", label);
  for (const Run& r : runs) std::printf(" %10s", cell(r).c_str());
  std::printf("\n");
}

std::string fmt(const char* format, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Per take with behaviour truth: labanseg's behaviours (behaviours.h, default options) scored by
// frame accuracy (type_metrics.h); method-independent, so reported once per take.
struct BehaviourScore {
  std::size_t take = 0;  // index into the takes
  std::size_t behaviours = 0;
  FrameAccuracy accuracy;
  double seconds = 0.0;  // find_behaviours' wall time
};

std::vector<BehaviourScore> behaviour_scores(const std::vector<EvalTake>& takes) {
  std::vector<BehaviourScore> out;
  for (std::size_t k = 0; k < takes.size(); ++k) {
    if (takes[k].behaviours.empty()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    const BehaviourSegmentation b = find_behaviours(takes[k].tracks);
    BehaviourScore score;
    score.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    score.take = k;
    score.behaviours = b.behaviours.size();
    score.accuracy = behaviour_frame_accuracy(b.behaviours, takes[k].tracks, takes[k].behaviours);
    out.push_back(score);
  }
  return out;
}

// Per take with labelled motion truth: the truth spans themselves grouped into motion types
// (motion_types.h), so that the grouping is scored apart from any method's segmentation.
struct TruthTypeScore {
  std::size_t take = 0;
  TypePurity purity;
};

std::vector<TruthTypeScore> truth_type_scores(const std::vector<EvalTake>& takes, const MotionTypeOptions& options) {
  std::vector<TruthTypeScore> out;
  for (std::size_t k = 0; k < takes.size(); ++k) {
    const EvalTake& t = takes[k];
    if (std::none_of(t.truth.begin(), t.truth.end(), [](const TruthSpan& s) { return !s.label.empty(); })) continue;
    std::vector<Segment> spans;
    const double to30 = t.tracks.fps / t.tracks.native_fps;
    for (const TruthSpan& s : t.truth) {
      Segment seg;
      seg.start_frame30 = std::clamp(static_cast<int>(std::lround(s.start_frame * to30)), 0, t.tracks.frame_count() - 1);
      seg.end_frame30 = std::clamp(static_cast<int>(std::lround(s.end_frame * to30)), 0, t.tracks.frame_count() - 1);
      spans.push_back(seg);
    }
    assign_motion_types(t.tracks, spans, options);
    out.push_back({k, motion_type_purity(spans, t.tracks, t.truth)});
  }
  return out;
}

void print_truth_type_scores(const std::vector<TruthTypeScore>& scores, const std::vector<EvalTake>& takes) {
  if (scores.empty()) return;
  std::printf("\nmotion types of the truth spans themselves (motion_types.h) against their labels\n");
  for (const TruthTypeScore& s : scores) {
    std::printf("  %s: %d spans, %d types for %d labels, purity %.2f\n", takes[s.take].path.c_str(),
                s.purity.segments, s.purity.types, s.purity.labels, s.purity.share());
  }
}

void print_behaviour_scores(const std::vector<BehaviourScore>& scores, const std::vector<EvalTake>& takes) {
  if (scores.empty()) return;
  std::printf("\nbehaviours (labanseg behaviours) against the behaviour truth, frame accuracy (Krüger et al. 2017)\n");
  for (const BehaviourScore& s : scores) {
    std::printf("  %s: %zu behaviours of %d types (%d labels): strict %.1f %%, tolerant %.1f %% (%.2f s)\n",
                takes[s.take].path.c_str(), s.behaviours, s.accuracy.types, s.accuracy.labels,
                100.0 * s.accuracy.strict_share(), 100.0 * s.accuracy.tolerant_share(), s.seconds);
  }
}

void print_table(const std::vector<Run>& runs, const std::vector<EvalTake>& takes, double tolerance,
                 const MotionTypeOptions& options) {
  int spans = 0, annotators = 0;
  for (const EvalTake& t : takes) {
    spans += static_cast<int>(t.truth.size());
    annotators += static_cast<int>(spans_by_annotator(t.truth).size());
  }
  std::printf(
      "%zu take(s), %d manual span(s) from %d annotator segmentation(s), tolerance %.2f s\n",
      takes.size(), spans, annotators, tolerance);
  for (const EvalTake& t : takes) {
    std::printf("  %s: %.2f s, %zu span(s)%s\n", t.path.c_str(), t.take.duration_s(),
                t.truth.size(),
                t.behaviours.empty()
                    ? ""
                    : (", " + std::to_string(t.behaviours.size()) + " behaviour(s)").c_str());
  }
  std::printf("\n%-30s", "");
  for (const Run& r : runs) std::printf(" %10s", r.ev.method.c_str());
  std::printf("\n");
  print_row("Matched", runs, [](const Run& r) { return std::to_string(r.ev.counts.matched); });
  print_row("Unmatched in manual", runs,
            [](const Run& r) { return std::to_string(r.ev.counts.unmatched_manual); });
  print_row("Unmatched in automatic", runs,
            [](const Run& r) { return std::to_string(r.ev.counts.unmatched_auto); });
  print_row("Similarity score", runs,
            [](const Run& r) { return fmt("%.1f", r.ev.counts.similarity()); });
  if (takes.size() > 1) {
    for (std::size_t k = 0; k < takes.size(); ++k) {
      const std::string label =
          "  similarity " + takes[k].path.substr(takes[k].path.find_last_of('/') + 1);
      print_row(label.substr(0, 30).c_str(), runs,
                [k](const Run& r) { return fmt("%.1f", r.ev.per_take[k].counts.similarity()); });
    }
  }
  print_row("Boundary F1 (motion truth)", runs, [](const Run& r) { return fmt("%.2f", r.ev.boundary.f1()); });
  print_row("Automatic segments", runs, [](const Run& r) { return std::to_string(r.ev.segments); });
  if (std::any_of(runs.begin(), runs.end(), [](const Run& r) { return r.ev.types.segments > 0; })) {
    print_row("Motion type purity", runs, [](const Run& r) {
      return r.ev.types.segments == 0 ? std::string("-") : fmt("%.2f", r.ev.types.share());
    });
    print_row("  types found / labels", runs, [](const Run& r) {
      return std::to_string(r.ev.types.types) + "/" + std::to_string(r.ev.types.labels);
    });
  }
  print_row("Pair AUC", runs, [](const Run& r) {
    return std::isnan(r.ev.pair_auc) ? std::string("n/a") : fmt("%.3f", r.ev.pair_auc);
  });
  print_row("Candidate pairs (matching)", runs, [](const Run& r) {
    return r.ev.pairs == 0
               ? std::string("-")
               : std::to_string(r.ev.pairs) + " (" + std::to_string(r.ev.positive_pairs) + ")";
  });
  bool behaviours = false;
  for (const Run& r : runs) behaviours = behaviours || r.ev.has_behaviours;
  if (behaviours) {
    print_row("Behaviour boundary recall", runs, [](const Run& r) {
      return fmt("%.2f", r.ev.behaviour.recall()) + " " +
             std::to_string(r.ev.behaviour.truth_recalled) + "/" +
             std::to_string(r.ev.behaviour.truth_boundaries);
    });
    print_row("Behaviour boundary precision", runs, [](const Run& r) {
      return fmt("%.2f", r.ev.behaviour.precision()) + " " +
             std::to_string(r.ev.behaviour.detected_near_truth) + "/" +
             std::to_string(r.ev.behaviour.detected_boundaries);
    });
  }
  print_truth_type_scores(truth_type_scores(takes, options), takes);
  print_behaviour_scores(behaviour_scores(takes), takes);
  std::printf("\nparameters\n");
  for (const Run& r : runs) {
    std::printf("  %-9s %s  (%s)\n", r.ev.method.c_str(), params_text(r.ev.params).c_str(),
                r.params_source.c_str());
  }
}

nlohmann::json boundary_json(const BoundaryCounts& b) {
  return {{"recall", b.recall()},
          {"precision", b.precision()},
          {"f1", b.f1()},
          {"truth_boundaries", b.truth_boundaries},
          {"truth_recalled", b.truth_recalled},
          {"detected_boundaries", b.detected_boundaries},
          {"detected_near_truth", b.detected_near_truth}};
}

nlohmann::json to_json(const std::vector<Run>& runs, const std::vector<EvalTake>& takes, double tolerance,
                       const MotionTypeOptions& options) {
  nlohmann::json j;
  j["tolerance_s"] = tolerance;
  nlohmann::json jt = nlohmann::json::array();
  for (const EvalTake& t : takes) {
    jt.push_back({{"take", t.path},
                  {"duration_s", t.take.duration_s()},
                  {"manual_spans", t.truth.size()},
                  {"annotators", spans_by_annotator(t.truth).size()},
                  {"behaviours", t.behaviours.size()}});
  }
  for (const BehaviourScore& b : behaviour_scores(takes)) {
    jt[b.take]["behaviour_accuracy"] = {{"behaviours", b.behaviours},
                                        {"types", b.accuracy.types},
                                        {"labels", b.accuracy.labels},
                                        {"frames", b.accuracy.frames},
                                        {"strict", b.accuracy.strict_share()},
                                        {"tolerant", b.accuracy.tolerant_share()},
                                        {"seconds", b.seconds}};
  }
  for (const TruthTypeScore& t : truth_type_scores(takes, options)) {
    jt[t.take]["truth_types"] = {{"spans", t.purity.segments},
                                 {"types", t.purity.types},
                                 {"labels", t.purity.labels},
                                 {"purity", t.purity.share()}};
  }
  j["takes"] = jt;
  nlohmann::json jm = nlohmann::json::array();
  for (const Run& r : runs) {
    const MethodEvaluation& ev = r.ev;
    nlohmann::json m;
    m["method"] = ev.method;
    m["params"] = ev.params;
    m["params_source"] = r.params_source;
    m["matched"] = ev.counts.matched;
    m["unmatched_manual"] = ev.counts.unmatched_manual;
    m["unmatched_auto"] = ev.counts.unmatched_auto;
    m["similarity"] = ev.counts.similarity();
    m["segments"] = ev.segments;
    m["boundary"] = boundary_json(ev.boundary);
    m["pair_auc"] = std::isnan(ev.pair_auc) ? nlohmann::json(nullptr) : nlohmann::json(ev.pair_auc);
    m["pairs"] = ev.pairs;
    m["positive_pairs"] = ev.positive_pairs;
    if (ev.types.segments > 0) {
      m["motion_types"] = {{"purity", ev.types.share()},
                           {"segments", ev.types.segments},
                           {"types", ev.types.types},
                           {"labels", ev.types.labels}};
    }
    if (ev.has_behaviours) {
      m["behaviour"] = {{"recall", ev.behaviour.recall()},
                        {"precision", ev.behaviour.precision()},
                        {"truth_boundaries", ev.behaviour.truth_boundaries},
                        {"truth_recalled", ev.behaviour.truth_recalled},
                        {"detected_boundaries", ev.behaviour.detected_boundaries},
                        {"detected_near_truth", ev.behaviour.detected_near_truth}};
    }
    nlohmann::json per_take = nlohmann::json::array();
    for (const TakeEvaluation& te : ev.per_take) {
      nlohmann::json p = {{"take", te.take},
                          {"segments", te.segments},
                          {"matched", te.counts.matched},
                          {"unmatched_manual", te.counts.unmatched_manual},
                          {"unmatched_auto", te.counts.unmatched_auto},
                          {"similarity", te.counts.similarity()},
                          {"manual_spans", te.manual_spans},
                          {"boundary", boundary_json(te.boundary)}};
      if (te.types.segments > 0) {
        p["motion_types"] = {{"purity", te.types.share()}, {"types", te.types.types}, {"labels", te.types.labels}};
      }
      if (te.has_behaviours) {
        p["behaviour_recall"] = te.behaviour.recall();
        p["behaviour_precision"] = te.behaviour.precision();
      }
      per_take.push_back(p);
    }
    m["per_take"] = per_take;
    jm.push_back(m);
  }
  j["methods"] = jm;
  return j;
}

}  // namespace

int run_eval(int argc, char** argv) {
  ListArgs lists(argc, argv, 2, {"--truth", "--behaviours", "--params"});
  const Args args(lists.argc(), lists.argv(), 1, {"--json", "--downstream", "--list-features"});
  if (args.flag("--list-features")) {  // the downstream classifier's inputs, as a markdown table
    print_relational_feature_table();
    return 0;
  }
  args.allow_only({"--json", "--downstream", "--method", "--tolerance", "--chart", "--model", "--threads", "--suite",
                   "--source", "--roles", "--type-distance"});
  const double tolerance = tolerance_option(args);

  // Parameter files first: they are small, and a bad one should fail before takes load.
  std::map<std::string, std::pair<MethodParams, std::string>> from_files;
  std::vector<std::string> file_methods;
  for (const std::string& path : lists.list("--params")) {
    const ParamsFile f = read_params_file(path);
    if (from_files.count(f.method)) throw UsageError{"two --params files for method " + f.method};
    from_files[f.method] = {f.params, path};
    file_methods.push_back(f.method);
  }
  const std::vector<std::string> methods =
      args.has("--method") ? parse_method_list(args.value("--method"))
                           : (file_methods.empty() ? parse_method_list("all") : file_methods);
  for (const std::string& m : file_methods) parse_method_list(m);  // unknown method in a file

  const std::vector<LoadedSource> sources = suite_sources(args, false);
  if (!sources.empty() && (!args.positional().empty() || lists.has("--truth") || lists.has("--behaviours")))
    throw UsageError{"give TAKE... --truth CSV... or --suite FILE, not both"};
  std::vector<EvalTake> takes;
  std::vector<std::string> take_source;  // per take: its suite source ("" without --suite)
  if (sources.empty()) {
    takes = load_eval_takes(args.positional(), lists.list("--truth"), lists.list("--behaviours"),
                            args.value("--roles"));
  }
  for (const LoadedSource& s : sources) {
    for (const EvalTake& t : s.takes) {
      takes.push_back(t);
      take_source.push_back(s.name);
    }
  }
  EffortModel model;
  MethodContext context = method_context(args, methods, model);
  // --type-distance D: motion types cut at D body units (MotionTypeOptions::same_type_below).
  context.motion_types.same_type_below = args.number("--type-distance", context.motion_types.same_type_below);
  if (!(context.motion_types.same_type_below > 0.0 && context.motion_types.same_type_below <= 100.0)) {
    throw UsageError{"--type-distance is a distance in body units, 0 < D <= 100"};
  }

  std::vector<Run> runs;
  for (const std::string& name : methods) {
    const auto method = make_method(name);
    const auto it = from_files.find(name);
    const MethodParams params =
        resolve_params(*method, it == from_files.end() ? MethodParams{} : it->second.first);
    runs.push_back({evaluate_method(*method, params, takes, tolerance, context),
                    it == from_files.end() ? std::string("defaults") : it->second.second});
  }

  if (args.has("--chart")) {
    std::vector<ScoreBar> bars;
    for (const Run& r : runs) bars.push_back({r.ev.method, r.ev.counts.similarity()});
    write_score_chart_png(args.value("--chart"), "Similarity score to manual segmentation", bars);
  }
  DownstreamReport downstream;
  if (args.flag("--downstream")) {
    std::vector<MethodParams> params;
    for (const Run& r : runs) params.push_back(r.ev.params);
    downstream = run_downstream(takes, methods, params, context);
  }
  if (args.flag("--json")) {
    nlohmann::json j = to_json(runs, takes, tolerance, context.motion_types);
    for (std::size_t k = 0; k < take_source.size(); ++k) j["takes"][k]["source"] = take_source[k];
    if (args.flag("--downstream")) j["downstream"] = downstream_json(downstream, takes);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_table(runs, takes, tolerance, context.motion_types);
    if (args.flag("--downstream")) print_downstream(downstream, takes);
    if (args.has("--chart")) std::printf("\nchart     %s\n", args.value("--chart").c_str());
  }
  return 0;
}

}  // namespace labanseg::cli
