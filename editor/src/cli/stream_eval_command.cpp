// `labanseg stream-eval`: the runtime stream segmenter against `labanseg segment` (lma) on takes
// or a benchmark suite's sources (stream_evaluation.h; issue 20's figures): per take the offline
// segment count, the body stream's ended events, the share of offline segments they match
// within 0.5 s at both ends, overlaps, latency and, with truth, both similarities.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.h"
#include "commands.h"
#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/evaluation/benchmark_suite.h"
#include "labanseg/authoring/evaluation/stream_evaluation.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/authoring/segmentation/params_file.h"

namespace labanseg::cli {
namespace {

void print_take(const StreamTakeFigures& f) {
  const double share = f.offline_segments > 0 ? 100.0 * f.matched / f.offline_segments : 100.0;
  std::printf("%-44s offline %3d  ended %3d (%.2fx)  matched %5.1f %%  overlaps %d/%d  started %3d cancelled %3d  "
              "latency median %.2f s p95 %.2f s",
              f.take.c_str(), f.offline_segments, f.ended,
              f.offline_segments > 0 ? static_cast<double>(f.ended) / f.offline_segments : 0.0, share, f.body_overlaps,
              f.limb_overlaps, f.started, f.cancelled, quantile_of(f.latencies_s, 0.5), quantile_of(f.latencies_s, 0.95));
  if (f.has_truth) {
    std::printf("  similarity offline %.1f stream %.1f (%d spans; offline with whole behaviours %.1f)",
                f.offline_counts.similarity(), f.stream_counts.similarity(), f.truth_spans,
                f.offline_whole_counts.similarity());
  }
  std::printf("\n");
}

}  // namespace

int run_stream_eval(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--list", "--offline-moments"});
  args.allow_only({"--suite", "--source", "--truth", "--model", "--params", "--commit-delay", "--ranges-per-second",
                   "--tolerance", "--list", "--offline-moments", "--effort-after", "--scale-frames", "--warmup"});
  const EffortModel model = read_effort_model_file(effort_model_path(args.value("--model")));
  const SegmentationMethod* lma = shared_method("lma");
  MethodParams overrides;
  if (args.has("--params")) overrides = read_params_file(args.value("--params")).params;
  const MethodParams params = stream_lma_params(*lma, overrides);
  StreamOptions options = stream_options_for_lma(params);
  options.commit_delay_frames = static_cast<int>(args.integer("--commit-delay", options.commit_delay_frames));
  options.ranges_per_second = args.number("--ranges-per-second", options.ranges_per_second);
  options.effort_after_frames = static_cast<int>(args.integer("--effort-after", options.effort_after_frames));
  options.scale_frames = static_cast<int>(args.integer("--scale-frames", options.scale_frames));
  options.running_warmup_candidates = static_cast<int>(args.integer("--warmup", options.running_warmup_candidates));
  const double tolerance = args.number("--tolerance", 0.5);

  std::vector<EvalTake> takes;
  if (args.has("--suite")) {
    const Suite suite = read_suite(args.value("--suite"));
    const std::string only = args.value("--source");
    for (const SuiteSource& s : suite.sources) {
      if (!only.empty() && s.name != only) continue;
      for (EvalTake& t : load_source(s).takes) takes.push_back(std::move(t));
    }
    if (takes.empty()) throw UsageError{"no take in " + args.value("--suite") + (only.empty() ? "" : " source " + only)};
  } else {
    if (args.positional().empty()) throw UsageError{"give TAKE... or --suite FILE"};
    for (const std::string& path : args.positional()) takes.push_back(load_eval_take(path, args.value("--truth", "")));
  }
  std::printf("stream: commit delay %d frames, Effort windows %d before / %d after, ranges per second %.0f; offline: lma "
              "with the same parameters, at its motion level (behaviours not kept whole)\n",
              options.commit_delay_frames, options.effort_window_frames, options.effort_after_frames,
              options.ranges_per_second);
  int offline = 0, ended = 0, matched = 0, overlaps = 0, spans = 0;
  double sim_offline = 0.0, sim_stream = 0.0, sim_whole = 0.0;
  std::vector<double> latencies;
  for (const EvalTake& t : takes) {
    StreamOptions take_options = options;
    if (args.flag("--offline-moments")) {  // the ablation of the running standardisation
      SegmentationInput input;
      input.take = &t.take;
      input.tracks = &t.tracks;
      input.effort_model = &model;
      take_options.term_prior = lma_term_moments(input, params).with_count(std::int64_t{1} << 50);
    }
    const StreamTakeFigures f = evaluate_stream_take(t, model, params, take_options, tolerance);
    print_take(f);
    if (args.flag("--list")) {
      std::printf("  offline:");
      for (const auto& [a, b] : f.offline_spans) std::printf(" %d-%d", a, b);
      std::printf("\n  ended:  ");
      for (const auto& [a, b] : f.ended_spans) std::printf(" %d-%d", a, b);
      std::printf("\n");
    }
    offline += f.offline_segments;
    ended += f.ended;
    matched += f.matched;
    overlaps += f.body_overlaps + f.limb_overlaps;
    latencies.insert(latencies.end(), f.latencies_s.begin(), f.latencies_s.end());
    if (f.has_truth) {
      spans += f.truth_spans;
      sim_offline += f.offline_counts.similarity();
      sim_stream += f.stream_counts.similarity();
      sim_whole += f.offline_whole_counts.similarity();
    }
  }
  std::printf("total: offline %d, ended %d (%.2fx), matched %.1f %%, overlaps %d, latency median %.2f s p95 %.2f s",
              offline, ended, offline > 0 ? static_cast<double>(ended) / offline : 0.0,
              offline > 0 ? 100.0 * matched / offline : 100.0, overlaps, quantile_of(latencies, 0.5),
              quantile_of(latencies, 0.95));
  if (spans > 0) {
    std::printf(", similarity offline %.1f stream %.1f (%d spans; offline with whole behaviours %.1f)", sim_offline,
                sim_stream, spans, sim_whole);
  }
  std::printf("\n");
  return 0;
}

}  // namespace labanseg::cli
