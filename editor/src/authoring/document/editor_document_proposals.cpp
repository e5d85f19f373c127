// compute_proposals (editor_document.h): a method's proposals per arm and merged, plus the
// LMA heatmaps, and each row's motion types. Runs on the editor's worker thread; touches nothing but its arguments.
#include <algorithm>
#include <chrono>
#include <exception>
#include <map>
#include <thread>
#include <sstream>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/authoring/segmentation/motion_types.h"
#include "labanseg/authoring/segmentation/segment_merge.h"
#include "labanseg/authoring/segmentation/track_gaps.h"

namespace labanseg {

namespace {

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

LimbHeatmap heatmap_of(LmaLimbAnalysis&& a, bool dense) {
  LimbHeatmap h;
  h.limb = a.limb;
  h.dense = dense;
  h.band = std::move(a.band);
  h.start_smooth = std::move(a.start_smooth);
  h.end_smooth = std::move(a.end_smooth);
  h.start_minima = std::move(a.start_minima);
  h.end_minima = std::move(a.end_minima);
  h.candidate_frames = std::move(a.candidate_frames);
  return h;
}

// What the editor's methods read: the take's tracks, the model, every core, and `repeated`.
SegmentationInput editor_input(const LoadedTake& take, const EffortModel* model) {
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = model;
  // The worker thread's limbs are analysed one after the other, each on every core (the UI
  // thread only draws while it waits).
  input.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  input.repeated = true;  // the animator moves a slider: lma keeps the take's range features
  return input;
}

// Motion types over every row at once (assign_motion_types on the distinct spans of all rows):
// the same motion proposed by an arm's row and by the merged row gets one type, so one colour
// on the timeline. Each span is typed once: the merged row repeats the arms' segments, and
// identical twins would each make a tight cluster of two, which the clustering's cut prefers.
void type_rows(const BodyTracks& tracks, std::vector<ProposalRow>& rows) {
  std::map<std::pair<int, int>, std::size_t> index;  // (start, end) in 30 Hz frames -> distinct span
  std::vector<Segment> distinct;
  for (const ProposalRow& row : rows) {
    for (const Segment& s : row.segments) {
      if (index.emplace(std::make_pair(s.start_frame30, s.end_frame30), distinct.size()).second) distinct.push_back(s);
    }
  }
  assign_motion_types(tracks, distinct);
  for (ProposalRow& row : rows) {
    for (Segment& s : row.segments) {
      const Segment& typed = distinct[index.at({s.start_frame30, s.end_frame30})];
      s.type = typed.type;
      s.type_similarity = typed.type_similarity;
    }
  }
}

}  // namespace

ProposalSet compute_proposals(const LoadedTake& take, const EffortModel* model,
                              const std::string& method, const MethodParams& params,
                              const ProgressFn& progress, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  // The shared instance: `lma` answers a decoder-only parameter change from its cached analyses.
  const SegmentationMethod* m = shared_method(method);
  if (m == nullptr) {
    std::ostringstream known;
    for (const std::string& n : method_names()) known << " " << n;
    throw InputError("unknown method '" + method + "' (known:" + known.str() + ")");
  }
  const bool lma = method_needs_effort_model(method);
  if (lma && model == nullptr) {
    throw InputError("method " + method + " needs an Effort model (none is loaded)");
  }
  ProposalSet out;
  out.method = method;
  out.params = resolve_params(*m, params);

  const SegmentationInput input = editor_input(take, model);
  // Long gaps of the take (track_gaps.h): the LMA analyses skip them, and no row proposes across one.
  const std::vector<CandidateSpan> gaps = gap_spans(long_gaps(take.tracks));

  // Arms the method's own `arm` parameter keeps (0 both, 1 right, 2 left).
  const double arm_choice = out.params.count("arm") ? out.params.at("arm") : 0.0;
  struct ArmRow {
    const char* row;
    Limb limb;
    double arm_param;
  };
  std::vector<ArmRow> arms;
  if (arm_choice != 2.0) arms.push_back({kRowRightArm, Limb::kRightArm, 1.0});
  if (arm_choice != 1.0) arms.push_back({kRowLeftArm, Limb::kLeftArm, 2.0});
  const bool per_limb = out.params.count("arm") != 0;

  const bool lma_arms = lma && per_limb && out.params.count("limbs") && out.params.at("limbs") == 2.0;
  const int stages = lma_arms ? 2 : static_cast<int>(arms.size()) * (lma ? 2 : 1) + 1;
  int stage = 0;
  auto step = [&](const char* what) {
    if (progress) progress(static_cast<float>(stage) / static_cast<float>(stages), what);
    ++stage;
  };

  // LMA methods on arms (the default): each arm is analysed once; its segments are that
  // arm's row and, merged as PerLimbMethod::segment merges them, the merged row. This is the
  // methods' own computation (method_lma.cpp: segment_limb = analyse_limb_lma(...).segments);
  // editor_document_test checks the merged row against SegmentationMethod::segment.
  if (lma_arms) {
    LmaOptions options = lma_options(out.params, 1);
    options.gaps = gaps;
    std::vector<LmaLimbAnalysis> analyses(arms.size());
    std::vector<std::exception_ptr> errors(arms.size());
    auto analyse = [&](std::size_t k) {
      try {
        analyses[k] = analyse_limb_lma(*model, limb_frames(take.tracks, arms[k].limb), arms[k].limb, options);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    };
    step("both arms");
    // The two arms in parallel when there is a core for it.
    if (arms.size() == 2 && std::thread::hardware_concurrency() >= 2) {
      std::thread other(analyse, 1);
      analyse(0);
      other.join();
    } else {
      for (std::size_t k = 0; k < arms.size(); ++k) analyse(k);
    }
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    stage = stages - 1;
    if (cancelled(cancel)) return ProposalSet{method, out.params, {}, {}, 0.0, 0};
    step("merging");
    std::vector<std::vector<Segment>> per_arm;
    for (std::size_t k = 0; k < arms.size(); ++k) {
      std::vector<Segment> segs = analyses[k].segments;
      for (Segment& seg : segs) seg.limb = limb_name(arms[k].limb);
      out.rows.push_back(ProposalRow{arms[k].row, segs});
      per_arm.push_back(std::move(segs));
      out.heatmaps.push_back(heatmap_of(std::move(analyses[k]), options.search == SearchMode::kDense));
    }
    out.rows.push_back(
        ProposalRow{kRowMerged, merge_limb_segments(per_arm, out.params.at("merge_threshold_s"), take.tracks.fps)});
  } else {
    if (per_limb) {
      for (const ArmRow& arm : arms) {
        if (cancelled(cancel)) return ProposalSet{method, out.params, {}, {}, 0.0, 0};
        step(arm.row);
        MethodParams p = out.params;
        p["arm"] = arm.arm_param;
        p["limbs"] = 2.0;
        out.rows.push_back(ProposalRow{arm.row, m->segment(input, p)});
        if (lma) {
          if (cancelled(cancel)) return ProposalSet{method, out.params, {}, {}, 0.0, 0};
          step("heatmap");
          if (method == "lma") {  // its own picture: the pair score over the arm's candidates (cached)
            std::vector<LmaLimbAnalysis> picture = lma_scored_analyses(input, p);
            if (!picture.empty()) {
              out.heatmaps.push_back(heatmap_of(std::move(picture.front()), false));
              out.heatmaps.back().quantity = "score";
            }
          } else {
            LmaOptions options = lma_options(out.params, input.threads);
            options.gaps = gaps;
            out.heatmaps.push_back(heatmap_of(
                analyse_limb_lma(*model, limb_frames(take.tracks, arm.limb), arm.limb, options),
                options.search == SearchMode::kDense));
          }
        }
      }
    }
    if (cancelled(cancel)) return ProposalSet{method, out.params, {}, {}, 0.0, 0};
    step("merging");
    // The merged row is the method's own output, exactly what `labanseg segment` gives.
    out.rows.push_back(ProposalRow{kRowMerged, m->segment(input, out.params)});
  }
  // As `labanseg segment`: no proposal across a long gap.
  for (ProposalRow& row : out.rows) drop_segments_in_gaps(row.segments, gaps);
  type_rows(take.tracks, out.rows);
  if (progress) progress(1.f, "done");
  out.compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

WarmedWork warm_proposals(const LoadedTake& take, const EffortModel* model, const std::string& method,
                          const MethodParams& params, const std::atomic<bool>* cancel) {
  WarmedWork work;
  if (method != "lma" || model == nullptr) return work;
  const SegmentationMethod* m = shared_method(method);
  const MethodParams current = resolve_params(*m, params);
  if (current.at("dense") >= 0.5) return work;
  const std::vector<ParamSpec> specs = m->params();
  const auto threshold = std::find_if(specs.begin(), specs.end(),
                                      [](const ParamSpec& spec) { return spec.name == "pruned_speed_threshold"; });
  if (threshold == specs.end()) return work;
  const SegmentationInput input = editor_input(take, model);
  work.analyses = speculate_lma_analyses(input, current, threshold->step, cancel);
  MethodParams next = current;
  next[threshold->name] = std::min(threshold->max_value, current.at(threshold->name) + threshold->step);
  work.ranges = warm_lma_range_features(input, next, cancel);
  return work;
}

}  // namespace labanseg
