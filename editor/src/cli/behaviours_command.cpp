// `labanseg behaviours TAKE [--json] [--out FILE.json] [--picture FILE.png] [--truth CSV]
//   [--asf FILE.asf] [--take NAME] [--roles FILE.json] [--kernel-s S] [--window-s S] [--peak-fraction F]
//   [--min-gap-s S] [--min-silhouette V] [--type-scale X] [--refine-s S] [--pair-floor 0|1]`: the
//   take's behaviours (behaviours.h), each with its type; --truth scores them against behaviour
//   truth by frame accuracy (type_metrics.h).
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/evaluation/type_metrics.h"
#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/behaviours_file.h"

namespace labanseg::cli {

int run_behaviours(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--json"});
  args.allow_only({"--json", "--out", "--picture", "--truth", "--asf", "--take", "--roles", "--kernel-s", "--window-s",
                   "--peak-fraction", "--min-gap-s", "--min-silhouette", "--type-scale", "--refine-s", "--pair-floor"});
  BehaviourOptions options;
  // Seconds on the command line, 30 Hz frames inside.
  auto frames = [&](const char* flag, int fallback) {
    const double s = args.number(flag, fallback / 30.0);
    if (!(s >= 0.0 && s <= 60.0)) throw UsageError{std::string(flag) + " is 0..60 s"};
    return static_cast<int>(std::lround(s * 30.0));
  };
  options.half_width_frames = frames("--kernel-s", options.half_width_frames);
  options.activity_window_frames = frames("--window-s", options.activity_window_frames);
  options.min_gap_frames = frames("--min-gap-s", options.min_gap_frames);
  options.refine_frames = frames("--refine-s", options.refine_frames);
  options.peak_fraction = args.number("--peak-fraction", options.peak_fraction);
  options.clustering.min_silhouette = args.number("--min-silhouette", options.clustering.min_silhouette);
  options.type_scale = args.number("--type-scale", options.type_scale);
  if (!(options.type_scale >= 0.0 && options.type_scale <= 100.0)) throw UsageError{"--type-scale is 0..100"};
  const long long floor = args.integer("--pair-floor", options.pair_scale_floor ? 1 : 0);
  if (floor != 0 && floor != 1) throw UsageError{"--pair-floor is 0 or 1"};
  options.pair_scale_floor = floor == 1;
  if (options.half_width_frames < 1) throw UsageError{"--kernel-s must be at least 1/30 s"};
  if (!(options.peak_fraction >= 0.0 && options.peak_fraction <= 1.0)) throw UsageError{"--peak-fraction is 0..1"};
  if (!(options.clustering.min_silhouette >= -1.0 && options.clustering.min_silhouette <= 1.0)) {
    throw UsageError{"--min-silhouette is -1..1"};
  }
  if (args.positional().size() != 1) throw UsageError{"expected one TAKE file"};
  const std::string path = args.positional()[0];
  LoadOptions load;
  load.asf_path = args.value("--asf");
  load.animation = args.value("--take");
  load.roles_path = args.value("--roles");
  const Take take = load_take(path, load);
  const RoleMap roles = take_roles(take, load.roles_path);
  require_roles(take, roles, load.roles_path);
  const BodyTracks tracks = make_body_tracks(take, roles);
  const std::vector<TruthSpan> truth = args.has("--truth") ? read_truth_csv(args.value("--truth"), take.fps)
                                                           : std::vector<TruthSpan>();

  const auto t0 = std::chrono::steady_clock::now();
  const BehaviourSegmentation result = find_behaviours(tracks, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string json = behaviours_to_json(path, tracks, result);

  if (args.flag("--json")) {
    std::fputs(json.c_str(), stdout);
  } else {
    std::printf("%zu behaviours of %d types in a %.1f s take (found in %.3f s)\n", result.behaviours.size(),
                result.types, tracks.frame_count() / tracks.fps, seconds);
    std::printf("%4s %9s %9s %8s %8s %5s %6s\n", "id", "start_fr", "end_fr", "start_s", "end_s", "type", "sim");
    for (std::size_t k = 0; k < result.behaviours.size(); ++k) {
      const Behaviour& b = result.behaviours[k];
      const NativeBehaviour n = native_behaviour(tracks, b);
      std::printf("%4zu %9d %9d %8.2f %8.2f %5d %6.2f\n", k + 1, n.start_frame, n.end_frame, n.start_s, n.end_s,
                  b.type, b.type_similarity);
    }
  }
  if (!truth.empty()) {
    const FrameAccuracy a = behaviour_frame_accuracy(result.behaviours, tracks, truth);
    std::string mapping;
    for (std::size_t t = 0; t < a.label_of_type.size(); ++t) {
      mapping += (mapping.empty() ? "" : ", ") + std::to_string(t) + "=" +
                 (a.label_of_type[t].empty() ? std::string("(none)") : a.label_of_type[t]);
    }
    std::fprintf(args.flag("--json") ? stderr : stdout,
                 "frame accuracy against %s: strict %.1f %%, tolerant %.1f %% (%d frames; %d types, %d labels: %s)\n",
                 args.value("--truth").c_str(), 100.0 * a.strict_share(), 100.0 * a.tolerant_share(), a.frames,
                 a.types, a.labels, mapping.c_str());
  }
  if (args.has("--out")) {
    write_file_atomically(args.value("--out"), json);
    std::fprintf(args.flag("--json") ? stderr : stdout, "wrote %s\n", args.value("--out").c_str());
  }
  if (args.has("--picture")) {
    write_behaviours_png(args.value("--picture"), path + ": behaviours", tracks, result, truth);
    std::fprintf(args.flag("--json") ? stderr : stdout, "wrote %s\n", args.value("--picture").c_str());
  }
  return 0;
}

}  // namespace labanseg::cli
