// `labanseg make-sample [--out FILE.bvh] [--truth FILE.csv] [--seed N]`: writes the synthetic
// sample take (synthetic_take.h) and its true motion spans. With the defaults, run from the
// repository root, it reproduces assets/takes/sample.bvh and sample.truth.csv byte for byte.
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/evaluation/synthetic_take.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg::cli {
namespace {

// Creates the folder that will hold `path` (nothing when it is the current folder).
void make_parent_folder(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
    throw InputError::in_file(path,
                              "cannot create folder '" + folder.string() + "': " + ec.message());
}

}  // namespace

int run_make_sample(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  args.allow_only({"--out", "--truth", "--seed"});
  if (!args.positional().empty())
    throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const long long seed = args.integer("--seed", static_cast<long long>(kDefaultSampleSeed));
  if (seed < 0) throw UsageError{"--seed must be a whole number >= 0"};
  const std::string out = args.value("--out", "assets/takes/sample.bvh");
  const std::string truth = args.value("--truth", "assets/takes/sample.truth.csv");
  if (out.empty() || truth.empty()) throw UsageError{"--out and --truth need a file name"};
  make_parent_folder(out);
  make_parent_folder(truth);

  SyntheticTakeOptions options;
  options.seed = static_cast<std::uint64_t>(seed);
  const SyntheticTake sample = write_synthetic_sample(options, out, truth);
  std::printf("wrote %s (%d frames at %g fps, %.2f s, %d joints) and %s (%zu spans), seed %lld\n",
              out.c_str(), sample.take.frame_count, sample.take.fps, sample.take.duration_s(),
              sample.take.skeleton.joint_count(), truth.c_str(), sample.spans.size(), seed);
  return 0;
}

}  // namespace labanseg::cli
