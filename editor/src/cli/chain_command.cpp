// `labanseg chain CLIP... --out TAKE.bvh --truth FILE.csv [--seed N] [--transition S]
//  [--min-hold S] [--max-hold S] [--no-resample]`: one long take from isolated clips of one
// skeleton, each clip's span written as truth (clip_chain.h has the layout).
#include <cstdio>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/evaluation/clip_chain.h"
#include "labanseg/authoring/io/bvh_writer.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/truth_csv.h"

namespace labanseg::cli {

int run_chain(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--no-resample", "--quiet"});
  args.allow_only({"--out", "--truth", "--seed", "--transition", "--min-hold", "--max-hold",
                   "--no-resample", "--quiet"});
  if (args.positional().empty()) throw UsageError{"give at least one CLIP"};
  const std::string out = args.value("--out");
  const std::string truth = args.value("--truth");
  if (out.empty() || truth.empty())
    throw UsageError{"--out TAKE.bvh and --truth FILE.csv are required"};

  ClipChainOptions options;
  options.seed = args.seed("--seed", 1);
  options.transition_s = args.number("--transition", options.transition_s);
  options.min_hold_s = args.number("--min-hold", options.min_hold_s);
  options.max_hold_s = args.number("--max-hold", options.max_hold_s);
  options.resample = !args.flag("--no-resample");
  for (double v : {options.transition_s, options.min_hold_s, options.max_hold_s})
    if (!(v >= 0.0 && v <= 60.0))
      throw UsageError{"--transition, --min-hold and --max-hold must be in [0, 60] s"};
  if (options.min_hold_s > options.max_hold_s) throw UsageError{"--min-hold exceeds --max-hold"};

  const ClipChain chain = chain_clip_files(args.positional(), options);
  make_parent_folder(out);
  make_parent_folder(truth);
  write_bvh(chain.take, out);
  write_truth_csv(truth, chain.truth());

  std::printf("wrote %s (%d frames at %g fps, %.2f s) and %s (%zu spans), seed %llu\n", out.c_str(),
              chain.take.frame_count, chain.take.fps, chain.take.duration_s(), truth.c_str(),
              chain.clips.size(), static_cast<unsigned long long>(options.seed));
  if (!args.flag("--quiet")) {
    std::printf("transitions %d frames; holds", chain.transition_frames);
    for (int h : chain.hold_frames) std::printf(" %d", h);
    std::printf(" frames\n");
    for (const ChainedClip& c : chain.clips) {
      std::printf("  %-8s frames %d-%d (1-based) %s%s, turned %.1f deg\n", c.label.c_str(),
                  c.start_frame + 1, c.end_frame + 1, c.source.c_str(),
                  c.source_fps != chain.take.fps ? " (resampled)" : "",
                  c.heading_turn * 57.29577951308232);
    }
  }
  return 0;
}

}  // namespace labanseg::cli
