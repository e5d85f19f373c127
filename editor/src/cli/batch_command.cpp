// `labanseg batch INPUT... --out DIR [--method M] [--params FILE] [--model FILE] [--search S]
//   [--arm A] [--roles FILE.json] [--shard I/N | --shard-count N] [--jobs K] [--threads N]
//   [--heatmaps]` and `labanseg batch --merge DIR`: a whole library, resumable and sharded
// (docs/batch.md). Exit 0 when every take succeeded, 2 when some failed, 1 on a usage error.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "batch_progress.h"
#include "cli_args.h"
#include "commands.h"
#include "effort_model_path.h"
#include "labanseg/authoring/batch/batch_runner.h"
#include "labanseg/authoring/batch/batch_shard.h"
#include "labanseg/authoring/batch/batch_summary.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/input_error.h"
#include "method_args.h"

namespace fs = std::filesystem;

namespace labanseg::cli {

namespace {

constexpr int kSomeTakesFailed = 2;

// The program's version and build: a rebuilt labanseg (another size or time) redoes every take.
std::string program_identity() {
  std::string id = std::string("labanseg ") + LABANSEG_VERSION;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return id;
  const auto bytes = fs::file_size(exe, ec);
  const auto time = fs::last_write_time(exe, ec);
  if (ec) return id;
  return id + " build " + std::to_string(bytes) + ":" +
         std::to_string(std::chrono::duration_cast<std::chrono::seconds>(time.time_since_epoch()).count());
}

void print_totals(const BatchTotals& t, const std::string& summary_stem) {
  std::printf("%d takes: %d ok (%d up to date, not redone), %d failed; %d segments\nwrote %s.csv and %s.json\n",
              t.takes, t.ok, t.reused, t.failed, t.segments, summary_stem.c_str(), summary_stem.c_str());
}

int run_merge(const Args& args) {
  if (!args.positional().empty()) throw UsageError{"--merge DIR takes no INPUT"};
  const std::string folder = args.value("--merge");
  const BatchSummary merged = merge_batch_summaries(folder);
  const BatchTotals totals = batch_totals(merged.rows);
  print_totals(totals, summary_stem(folder, std::nullopt));
  return totals.failed > 0 ? kSomeTakesFailed : 0;
}

std::optional<BatchShard> chosen_shard(const Args& args) {
  if (args.has("--shard")) return parse_shard(args.value("--shard"));
  const long long completions = args.integer("--shard-count", 0);
  if (completions < 0 || completions > 1000000) throw UsageError{"--shard-count is 1..1000000"};
  return shard_from_environment([](const char* name) { return std::getenv(name); }, static_cast<int>(completions));
}

}  // namespace

int run_batch(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--heatmaps"});
  args.allow_only({"--out", "--method", "--params", "--model", "--search", "--arm", "--roles", "--shard",
                   "--shard-count", "--jobs", "--threads", "--heatmaps", "--merge"});
  if (args.has("--merge")) return run_merge(args);
  if (args.positional().empty()) throw UsageError{"expected at least one INPUT (take file, folder or manifest)"};
  if (!args.has("--out")) throw UsageError{"--out DIR is required"};
  const MethodChoice method = method_choice(args);
  if (args.flag("--heatmaps") && !method_needs_effort_model(method.name)) {
    throw UsageError{"--heatmaps draws the deviation of the lma methods"};
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const long long jobs = args.integer("--jobs", 1);
  if (jobs < 1 || jobs > 256) throw UsageError{"--jobs is 1..256"};
  // Each take's segmentation gets its share of the cores, so jobs x threads fits them.
  const long long threads = args.integer("--threads", std::max<long long>(1, cores / jobs));
  if (threads < 1 || threads > 256) throw UsageError{"--threads is 1..256"};
  const std::optional<BatchShard> shard = chosen_shard(args);

  BatchOptions options;
  options.out_dir = args.value("--out");
  options.request.method = method.name;
  options.request.params = method.params;
  options.request.load.roles_path = args.value("--roles");
  options.request.threads = static_cast<int>(threads);
  options.program = program_identity();
  options.heatmaps = args.flag("--heatmaps");
  options.jobs = static_cast<int>(jobs);
  EffortModel model;
  if (method_needs_effort_model(method.name)) {
    const std::string model_path = effort_model_path(args.value("--model"));
    model = read_effort_model_file(model_path);
    options.request.effort_model = &model;
    options.model_digest = file_digest(model_path);
  }
  if (args.has("--roles")) options.roles_digest = file_digest(args.value("--roles"));

  std::vector<std::string> notes;
  const std::vector<BatchTake> all = collect_batch_takes(args.positional(), &notes);
  for (const std::string& n : notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  std::vector<BatchTake> takes;
  if (shard) {
    for (std::size_t i : shard_takes(all, *shard)) takes.push_back(all[i]);
    std::printf("shard %d of %d (0-based): %zu of %zu takes\n", shard->index, shard->count, takes.size(), all.size());
  } else {
    takes = all;
    std::printf("%zu takes\n", takes.size());
  }
  std::fflush(stdout);

  BatchProgressPrinter printer(takes.size(), isatty(fileno(stderr)) != 0);
  BatchSummary summary;
  summary.shard = shard;
  summary.method = method.name;
  summary.rows = run_batch(takes, options,
                           [&](const BatchRow& row, std::size_t finished) { printer.take_finished(row, finished); });
  printer.finish();
  const std::string stem = summary_stem(options.out_dir, shard);
  write_batch_summary(stem, summary);
  const BatchTotals totals = batch_totals(summary.rows);
  print_totals(totals, stem);
  return totals.failed > 0 ? kSomeTakesFailed : 0;
}

}  // namespace labanseg::cli
