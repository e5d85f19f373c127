// `labanseg segment TAKE [--method M] [--model MODEL] [--search pruned|dense]
//   [--arm left|right|both] [--params FILE] [--out FILE.json] [--heatmap FILE.png]
//   [--truth CSV] [--threads N] [--asf FILE.asf] [--take NAME] [--roles FILE.json]`: the product's
//   main job. --take names the FBX animation stack (or glTF animation) to segment.
#include <cstdio>
#include <thread>

#include "cli_args.h"
#include "commands.h"
#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/segmentation/segments_file.h"
#include "labanseg/authoring/segmentation/take_segmentation.h"
#include "method_args.h"

namespace labanseg::cli {

namespace {

void print_summary(const SegmentsFile& file) {
  std::printf("%zu segments (%s)\n", file.segments.size(), file.method.c_str());
  std::printf("%4s %9s %9s %8s %8s %6s %5s  %-10s %s\n", "id", "start_fr", "end_fr", "start_s", "end_s", "conf",
              "type", "limb", "effort");
  for (const StoredSegment& s : file.segments) {
    std::string effort;
    if (s.segment.has_effort) {
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const int best = winning_element(s.segment, EffortFactor(f));
        if (best != 1) effort += std::string(effort.empty() ? "" : " ") + effort_element_name(EffortFactor(f), best);
      }
      if (effort.empty()) effort = "neutral";
    }
    std::printf("%4d %9d %9d %8.2f %8.2f %6.2f %5d  %-10s %s\n", s.id, s.start_frame, s.end_frame, s.start_s,
                s.end_s, s.segment.confidence, s.segment.type, s.segment.limb.c_str(), effort.c_str());
  }
}

}  // namespace

int run_segment(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  args.allow_only({"--method", "--model", "--search", "--arm", "--params", "--out", "--heatmap", "--truth",
                   "--threads", "--asf", "--take", "--roles"});
  if (args.positional().size() != 1) throw UsageError{"expected one TAKE file"};
  const MethodChoice method = method_choice(args);
  const long long threads = args.integer("--threads", std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 256) throw UsageError{"--threads is 1..256"};
  if (args.has("--heatmap") && !method_needs_effort_model(method.name)) {
    throw UsageError{"--heatmap draws the deviation of the lma methods"};
  }

  TakeSegmentationRequest request;
  request.take_path = args.positional()[0];
  request.load.asf_path = args.value("--asf");
  request.load.animation = args.value("--take");
  request.load.roles_path = args.value("--roles");
  request.method = method.name;
  request.params = method.params;
  request.threads = static_cast<int>(threads);
  EffortModel model;
  if (method_needs_effort_model(method.name)) {
    model = read_effort_model_file(effort_model_path(args.value("--model")));
    request.effort_model = &model;
  }
  const TakeSegmentation result = segment_take(request);
  for (const std::string& w : result.warnings) std::fprintf(stderr, "warning: %s: %s\n", request.take_path.c_str(), w.c_str());
  print_summary(result.file);
  if (args.has("--out")) {
    write_segments_file(args.value("--out"), result.file);
    std::printf("wrote %s\n", args.value("--out").c_str());
  }
  if (args.has("--heatmap")) {
    write_take_heatmap(args.value("--heatmap"), request, result, args.value("--truth"));
    std::printf("wrote %s\n", args.value("--heatmap").c_str());
  }
  return 0;
}

}  // namespace labanseg::cli
