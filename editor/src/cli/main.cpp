// labanseg — command-line front end. Usage: labanseg COMMAND [ARGS...]; `labanseg help`.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/io/input_error.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* usage;
  int usage_exit = 2;  // exit code for a bad command line (batch: 1, as schedulers expect; 2 = takes failed)
};

const Command kCommands[] = {
    {"info", labanseg::cli::run_info,
     "info TAKE [--json] [--asf FILE.asf] [--take NAME] [--roles FILE.json]   format, joints, roles, frames, fps, gaps, FBX stacks"},
    {"segment", labanseg::cli::run_segment,
     "segment TAKE [--method lma|lma-paper|velocity|kcs|pca|grid|random] [--model MODEL] [--search pruned|dense] "
     "[--arm left|right|both] [--params FILE] [--out FILE.json] [--heatmap FILE.png] [--truth CSV] [--threads N] [--asf FILE.asf] [--take NAME] [--roles FILE.json]"},
    {"bench", labanseg::cli::run_bench, "bench [--only NAME]   benchmarks: figure, target, ratio"},
    {"eval", labanseg::cli::run_eval,
     "eval TAKE... --truth CSV... [--behaviours CSV...] [--method all|M,...] [--params FILE...] [--tolerance S] [--model MODEL] [--threads N] [--roles FILE.json] [--json] [--chart FILE.png] [--downstream] [--type-distance D] | eval --suite FILE [--source NAME] ... | eval --list-features   Table 3 (and 4): methods against manual segments"},
    {"tune", labanseg::cli::run_tune,
     "tune TAKE... --truth CSV... --method M --out PARAMS.json [--tolerance S] [--max-evaluations N] [--model MODEL] [--threads N] [--params START.json] [--roles FILE.json] [--fixed NAME,...] [--free NAME,...] | tune --suite FILE [--hold-out NAME | --source NAME] ...   grid descent of a method's granularity parameters (over takes, or a benchmark suite's sources)"},
    {"chain", labanseg::cli::run_chain,
     "chain CLIP... --out TAKE.bvh --truth FILE.csv [--seed N] [--transition S] [--min-hold S] [--max-hold S] [--no-resample] [--quiet]   one take from clips of one skeleton, spans as truth"},
    {"make-sample", labanseg::cli::run_make_sample,
     "make-sample [--out assets/takes/sample.bvh] [--truth assets/takes/sample.truth.csv] [--seed N]   synthetic sample take + true spans"},
    {"train", labanseg::cli::run_train,
     "train [--corpus DIR] --out MODEL [--restarts N] [--max-shift S] [--seed N] [--threads N] [--no-standardize] [--pca] [--report docs/effort.md]   train the Effort classifier"},
    {"effort", labanseg::cli::run_effort,
     "effort TAKE... [--model MODEL] [--start-frame A --end-frame B] [--arm auto|left|right] [--roles FILE.json] [--no-standardize] [--json]   Effort of whole takes or a frame range"},
    {"export", labanseg::cli::run_export,
     "export TAKE --segments FILE.json [--accept all|non-overlapping|ID,...] [--names FILE] [--state-machine IN.json]\n"
     "                   [--states clips|types [--order sequence|random]] [--sidecar OUT.json]\n"
     "                   [--asf FILE.asf] [--take NAME] --out FILE.glb   accepted segments as glTF clips + state machine (docs/export.md)"},
    {"batch", labanseg::cli::run_batch,
     "batch INPUT... --out DIR [--method M] [--params FILE] [--model MODEL] [--search pruned|dense] [--arm left|right|both] [--roles FILE.json]\n"
     "                   [--shard I/N | --shard-count N] [--jobs K] [--threads N] [--heatmaps] | batch --merge DIR\n"
     "                   a library of takes (files, folders, manifests): segments JSON per take, DIR/summary.csv/.json; resumable, sharded (docs/batch.md)",
     1},
    {"behaviours", labanseg::cli::run_behaviours,
     "behaviours TAKE [--json] [--out FILE.json] [--picture FILE.png] [--truth CSV] [--asf FILE.asf] [--take NAME] [--roles FILE.json] [--kernel-s S] [--window-s S] [--peak-fraction F] [--min-gap-s S] [--min-silhouette V] [--type-scale X] [--refine-s S] [--pair-floor 0|1]   stretches of one activity (walk, jump, punches) with their types, found without labels (docs/behaviours.md)"},
    {"stream-eval", labanseg::cli::run_stream_eval,
     "stream-eval (TAKE... [--truth CSV] | --suite FILE [--source NAME]) [--model MODEL] [--params FILE] [--commit-delay N] "
     "[--effort-after N] [--ranges-per-second N] [--tolerance S] [--list] [--offline-moments] [--scale-frames N] [--warmup N]   "
     "the runtime stream's events against offline lma (docs/runtime.md)"},
};

void print_help() {
  std::printf("labanseg — segment motion capture into short motions with Laban Effort\n\nusage:\n");
  for (const Command& c : kCommands) std::printf("  labanseg %s\n", c.usage);
  std::printf(
      "\n--roles FILE.json maps joint roles by hand ({\"left_wrist\": \"Hand_L\", \"pelvis\": [\"LASI\", \"RASI\"]});\n"
      "roles it leaves out are detected from the joint names. With several takes (eval, tune,\n"
      "effort) the one file applies to every take.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 || std::strcmp(argv[1], "--help") == 0) {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    try {
      return c.run(argc, argv);
    } catch (const labanseg::cli::UsageError& e) {
      std::fprintf(stderr, "labanseg %s: %s\nusage: labanseg %s\n", c.name, e.message.c_str(), c.usage);
      return c.usage_exit;
    } catch (const labanseg::InputError& e) {
      std::fprintf(stderr, "labanseg %s: %s\n", c.name, e.what());
      return 1;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "labanseg %s: out of memory\n", c.name);
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "labanseg %s: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "labanseg: unknown command '%s' (see labanseg help)\n", argv[1]);
  return 2;
}
