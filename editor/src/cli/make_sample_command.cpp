// `labanseg make-sample [--out FILE.bvh] [--truth FILE.csv] [--seed N]`: writes the synthetic
// sample take (synthetic_take.h) and its true motion spans. With the defaults, run from the
// repository root, it reproduces assets/takes/sample.bvh and sample.truth.csv byte for byte.
#include <cstdio>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/evaluation/synthetic_take.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg::cli {

int run_make_sample(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  args.allow_only({"--out", "--truth", "--seed"});
  if (!args.positional().empty())
    throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::uint64_t seed = args.seed("--seed", kDefaultSampleSeed);
  const std::string out = args.value("--out", "assets/takes/sample.bvh");
  const std::string truth = args.value("--truth", "assets/takes/sample.truth.csv");
  if (out.empty() || truth.empty()) throw UsageError{"--out and --truth need a file name"};
  make_parent_folder(out);
  make_parent_folder(truth);

  SyntheticTakeOptions options;
  options.seed = seed;
  const SyntheticTake sample = write_synthetic_sample(options, out, truth);
  std::printf("wrote %s (%d frames at %g fps, %.2f s, %d joints) and %s (%zu spans), seed %llu\n",
              out.c_str(), sample.take.frame_count, sample.take.fps, sample.take.duration_s(),
              sample.take.skeleton.joint_count(), truth.c_str(), sample.spans.size(),
              static_cast<unsigned long long>(seed));
  return 0;
}

}  // namespace labanseg::cli
