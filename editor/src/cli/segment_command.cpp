// `labanseg segment TAKE [--method M] [--model MODEL] [--search pruned|dense]
//   [--arm left|right|both] [--params FILE] [--out FILE.json] [--heatmap FILE.png]
//   [--truth CSV] [--threads N]`: the product's main job.
#include <cstdio>
#include <thread>

#include "cli_args.h"
#include "commands.h"
#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/params_file.h"
#include "labanseg/authoring/segmentation/segmentation_picture.h"
#include "labanseg/authoring/segmentation/segments_file.h"
#include "labanseg/authoring/segmentation/track_gaps.h"

namespace labanseg::cli {

namespace {

bool is_lma(const std::string& method) { return method == "lma" || method == "lma-paper"; }

void print_summary(const SegmentsFile& file) {
  std::printf("%zu segments (%s)\n", file.segments.size(), file.method.c_str());
  std::printf("%4s %9s %9s %8s %8s %6s  %-10s %s\n", "id", "start_fr", "end_fr", "start_s", "end_s", "conf",
              "limb", "effort");
  for (const StoredSegment& s : file.segments) {
    std::string effort;
    if (s.segment.has_effort) {
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const float* o = &s.segment.effort[static_cast<std::size_t>(f * 3)];
        int best = 0;
        for (int e = 1; e < 3; ++e) best = o[e] > o[best] ? e : best;
        if (best != 1) effort += std::string(effort.empty() ? "" : " ") + effort_element_name(EffortFactor(f), best);
      }
      if (effort.empty()) effort = "neutral";
    }
    std::printf("%4d %9d %9d %8.2f %8.2f %6.2f  %-10s %s\n", s.id, s.start_frame, s.end_frame, s.start_s,
                s.end_s, s.segment.confidence, s.segment.limb.c_str(), effort.c_str());
  }
}

}  // namespace

int run_segment(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  args.allow_only({"--method", "--model", "--search", "--arm", "--params", "--out", "--heatmap", "--truth",
                   "--threads", "--asf", "--roles"});
  if (args.positional().size() != 1) throw UsageError{"expected one TAKE file"};
  const std::string take_path = args.positional()[0];

  // Parameters: the file's (if any), then the command line's.
  MethodParams overrides;
  std::string method_name = args.value("--method", "lma");
  if (args.has("--params")) {
    const ParamsFile params = read_params_file(args.value("--params"));
    if (!args.has("--method")) method_name = params.method;
    if (params.method != method_name) {
      throw InputError::in_file(args.value("--params"), "holds parameters of method " + params.method +
                                                            ", not " + method_name);
    }
    overrides = params.params;
  }
  const auto method = make_method(method_name);
  if (!method) throw UsageError{"unknown method '" + method_name + "'"};
  const std::string search = args.value("--search", "pruned");
  if (search != "pruned" && search != "dense") throw UsageError{"--search is pruned or dense"};
  if (is_lma(method_name)) overrides["dense"] = search == "dense" ? 1.0 : 0.0;
  else if (args.has("--search")) throw UsageError{"--search applies to the lma methods only"};
  const std::string arm = args.value("--arm", "both");
  if (arm != "both" && arm != "left" && arm != "right") throw UsageError{"--arm is left, right or both"};
  if (arm != "both") overrides["arm"] = arm == "right" ? 1.0 : 2.0;
  const MethodParams params = resolve_params(*method, overrides);
  const long long threads = args.integer("--threads", std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 256) throw UsageError{"--threads is 1..256"};

  LoadOptions load;
  load.asf_path = args.value("--asf");
  const Take take = load_take(take_path, load);
  const RoleMap roles = take_roles(take, args.value("--roles"));
  require_roles(take, roles, args.value("--roles"));
  const BodyTracks tracks = make_body_tracks(take, roles);
  if (tracks.frame_count() < kMinSegmentFrames) {
    throw InputError::in_file(take_path, "the take lasts " + std::to_string(tracks.frame_count()) +
                                             " frames at 30 Hz; segmenting needs at least " +
                                             std::to_string(kMinSegmentFrames) + " (0.67 s)");
  }

  EffortModel model;
  SegmentationInput input;
  input.take = &take;
  input.tracks = &tracks;
  input.threads = static_cast<int>(threads);
  if (is_lma(method_name)) {
    model = read_effort_model_file(effort_model_path(args.value("--model")));
    input.effort_model = &model;
  }
  // Long gaps: named on stderr, and no segment may have a frame inside one (track_gaps.h).
  const std::vector<TrackGap> gaps = long_gaps(tracks);
  for (const TrackGap& g : gaps) {
    std::fprintf(stderr, "warning: %s: %s; no segment spans it\n", take_path.c_str(), describe_gap(g).c_str());
  }
  const std::vector<CandidateSpan> gap_frames = gap_spans(gaps);
  std::vector<Segment> segments = method->segment(input, params);
  const std::size_t dropped = drop_segments_in_gaps(segments, gap_frames);
  if (dropped > 0) {
    std::fprintf(stderr, "warning: %s: %zu segment(s) with frames inside a long gap dropped\n", take_path.c_str(),
                 dropped);
  }
  const SegmentsFile file = make_segments_file(take_path, tracks, method_name, params, segments);
  print_summary(file);
  if (args.has("--out")) {
    write_segments_file(args.value("--out"), file);
    std::printf("wrote %s\n", args.value("--out").c_str());
  }

  if (args.has("--heatmap")) {
    if (!is_lma(method_name)) throw UsageError{"--heatmap draws the deviation of the lma methods"};
    std::vector<LmaLimbAnalysis> analyses;
    if (method_name == "lma") {
      analyses = lma_scored_analyses(input, params);  // the band holds lma's pair score
    } else {
      LmaOptions options = lma_options(params, input.threads);
      options.gaps = gap_frames;
      for (Limb limb : selected_limbs(tracks, params.at("limbs"), params.at("arm"))) {
        analyses.push_back(analyse_limb_lma(model, limb_frames(tracks, limb), limb, options));
      }
    }
    SegmentationPicture picture;
    picture.title = take_path + "  (" + method_name + ", " + search + ")";
    for (const LmaLimbAnalysis& a : analyses) picture.limbs.push_back(&a);
    picture.merged = segments;
    if (method_name == "lma") picture.band_quantity = "pair score (0 = best)";
    if (args.has("--truth")) {
      for (const TruthSpan& t : read_truth_csv(args.value("--truth"), take.fps)) {
        picture.truth.push_back(TruthMark{static_cast<int>(t.start_s * tracks.fps + 0.5),
                                          static_cast<int>(t.end_s * tracks.fps + 0.5), t.label});
      }
    }
    write_segmentation_png(args.value("--heatmap"), picture);
    std::printf("wrote %s\n", args.value("--heatmap").c_str());
  }
  return 0;
}

}  // namespace labanseg::cli
