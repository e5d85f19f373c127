// `labanseg train`: trains the Effort classifier on the perform-effort corpus and writes the
// model file the runtime reads; with --report also cross-validates and writes docs/effort.md.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/effort/effort_cross_validation.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/effort_report.h"
#include "labanseg/runtime/feature_bank.h"

namespace labanseg::cli {
namespace {

std::string default_corpus() {
#ifdef LABANSEG_DEFAULT_DATA_DIR
  return std::string(LABANSEG_DEFAULT_DATA_DIR) + "/perform-effort";
#else
  return "../shared/data/perform-effort";
#endif
}

void print_cv(const EffortCvResult& r) {
  std::printf("%-22s", r.protocol.c_str());
  for (int f = 0; f < kEffortFactorCount; ++f)
    std::printf(" %s %5.1f%%", effort_factor_name(EffortFactor(f)), 100.0 * r.accuracy(f));
  std::printf("  mean %5.1f%%  (majority %4.1f%%, %.0f s)\n", 100.0 * r.mean_accuracy(),
              100.0 * r.majority_rate(0), r.seconds);
  std::fflush(stdout);
}

std::string model_description(const EffortTrainOptions& options, const std::string& corpus,
                              int clips) {
  return "labanseg train --restarts " + std::to_string(options.restarts) + " --max-shift " +
         std::to_string(options.max_shift) + " --seed " + std::to_string(options.seed) +
         (options.per_group_standardization ? "" : " --no-standardize") +
         (options.pca ? " --pca" : "") + "; corpus " +
         std::filesystem::path(corpus).filename().string() + " (" + std::to_string(clips) +
         " clips)";
}

}  // namespace

double bench_effort_training(const std::string& data_dir) {
  const std::string corpus = data_dir + "/perform-effort";
  if (!std::filesystem::is_directory(corpus)) return -1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const EffortTrainOptions options;
  const EffortTrainingSet set =
      make_effort_training_set(load_effort_corpus(corpus), options.max_shift, options.threads);
  const EffortTrainedModel trained = train_effort_model(set, options);
  const RawEffortModel raw =
      build_raw_effort_model(trained, FeatureBank::feature_count(), effort_bank_signature(),
                             model_description(options, corpus, set.clip_count()));
  const std::size_t bytes = serialize_effort_model(raw).size();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "  effort_train: %d clips, %d shift classifiers x 4 nets x %d restarts, %zu-byte model\n",
      set.clip_count(), effort_shift_count(options.max_shift), options.restarts, bytes);
  return seconds;
}

int run_train(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--no-standardize", "--pca", "--quiet", "--loo", "--loao"});
  args.allow_only({"--corpus", "--out", "--restarts", "--max-shift", "--seed", "--threads",
                   "--no-standardize", "--pca", "--quiet", "--report", "--report-restarts",
                   "--fixed-k", "--fixed-hidden", "--saliency-rounds", "--loo", "--loao"});
  if (!args.positional().empty())
    throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::string out = args.value("--out");
  const std::string report = args.value("--report");
  const bool evaluate_only = args.flag("--loo") || args.flag("--loao");
  if (out.empty() && report.empty() && !evaluate_only) throw UsageError{"--out MODEL is required"};

  EffortTrainOptions options;
  options.restarts = static_cast<int>(args.integer("--restarts", options.restarts));
  options.max_shift = static_cast<int>(args.integer("--max-shift", options.max_shift));
  options.seed = args.seed("--seed", options.seed);
  options.threads = static_cast<int>(args.integer("--threads", options.threads));
  options.per_group_standardization = !args.flag("--no-standardize");
  options.pca = args.flag("--pca");
  options.fixed_k = static_cast<int>(args.integer("--fixed-k", 0));
  options.fixed_hidden = static_cast<int>(args.integer("--fixed-hidden", 0));
  options.saliency.rounds =
      static_cast<int>(args.integer("--saliency-rounds", options.saliency.rounds));
  if (options.restarts < 1 || options.restarts > 1000)
    throw UsageError{"--restarts must be in [1, 1000]"};
  if (options.max_shift < 0 || options.max_shift > kEffortModelMaxShift) {
    throw UsageError{"--max-shift must be in [0, " + std::to_string(kEffortModelMaxShift) + "]"};
  }
  if (options.threads < 1 || options.threads > 64) throw UsageError{"--threads must be in [1, 64]"};
  if (options.saliency.rounds < 1) throw UsageError{"--saliency-rounds must be >= 1"};
  const bool quiet = args.flag("--quiet");
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const EffortProgress progress = [&](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "[%6.1f s] %s\n", elapsed(), line.c_str());
  };

  const std::string corpus = args.value("--corpus", default_corpus());
  progress("loading " + corpus);
  const std::vector<EffortClip> clips = load_effort_corpus(corpus);
  const EffortTrainingSet set = make_effort_training_set(clips, options.max_shift, options.threads);
  progress(std::to_string(set.clip_count()) + " clips, " + std::to_string(set.group_names.size()) +
           " actions, " + std::to_string(set.feature_count) + " features");

  if (evaluate_only) {
    if (args.flag("--loo")) print_cv(effort_leave_one_out(set, options, nullptr, progress));
    if (args.flag("--loao")) print_cv(effort_leave_one_action_out(set, options, nullptr, progress));
    return 0;
  }

  EffortReportInputs inputs;
  if (!out.empty() || !report.empty()) {
    const EffortTrainedModel trained = train_effort_model(set, options, progress);
    const double train_seconds = elapsed();
    const std::string description = model_description(options, corpus, set.clip_count());
    const RawEffortModel raw = build_raw_effort_model(trained, FeatureBank::feature_count(),
                                                      effort_bank_signature(), description);
    if (!out.empty()) {
      write_effort_model_file(out, raw);
      progress("wrote " + out + " (" + std::to_string(serialize_effort_model(raw).size()) +
               " bytes) after " + std::to_string(static_cast<int>(train_seconds)) + " s");
    }
    inputs.trained = &trained;
    inputs.train_seconds = train_seconds;
    if (!report.empty()) {
      inputs.report_restarts =
          static_cast<int>(args.integer("--report-restarts", options.restarts));
      write_effort_report(set, options, inputs, report, progress);
      progress("wrote " + report);
    }
  }
  return 0;
}

}  // namespace labanseg::cli
