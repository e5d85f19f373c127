#include "labanseg/authoring/evaluation/evaluation.h"

#include <algorithm>
#include <limits>

#include "labanseg/authoring/evaluation/pair_auc.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/motion_types.h"

namespace labanseg {

namespace {

std::vector<TimeSpan> truth_time_spans(const std::vector<TruthSpan>& truth) {
  std::vector<TimeSpan> out;
  out.reserve(truth.size());
  for (const TruthSpan& t : truth) out.push_back({t.start_s, t.end_s});
  return out;
}

SegmentationInput input_of(const EvalTake& t, const MethodContext& context) {
  SegmentationInput input;
  input.take = &t.take;
  input.tracks = &t.tracks;
  input.effort_model = context.effort_model;
  input.threads = context.threads;
  return input;
}

double take_duration_s(const BodyTracks& tracks) {
  return tracks.native_fps > 0.0 && tracks.native_frame_count > 1
             ? (tracks.native_frame_count - 1) / tracks.native_fps
             : (tracks.frame_count() > 1 ? (tracks.frame_count() - 1) / tracks.fps : 0.0);
}

}  // namespace

EvalTake load_eval_take(const std::string& take_path, const std::string& truth_csv,
                        const std::string& behaviours_csv, const std::string& roles_path) {
  EvalTake t;
  t.path = take_path;
  t.take = load_take(take_path);
  const RoleMap roles = take_roles(t.take, roles_path);
  require_roles(t.take, roles, roles_path);
  t.tracks = make_body_tracks(t.take, roles);
  if (!truth_csv.empty() && truth_csv != "-") t.truth = read_truth_csv(truth_csv, t.take.fps);
  if (!behaviours_csv.empty() && behaviours_csv != "-") {
    t.behaviours = read_truth_csv(behaviours_csv, t.take.fps);
  }
  return t;
}

std::vector<std::vector<TimeSpan>> spans_by_annotator(const std::vector<TruthSpan>& truth) {
  std::vector<std::string> names;
  std::vector<std::vector<TimeSpan>> groups;
  for (const TruthSpan& t : truth) {
    std::size_t g = 0;
    while (g < names.size() && names[g] != t.annotator) ++g;
    if (g == names.size()) {
      names.push_back(t.annotator);
      groups.emplace_back();
    }
    groups[g].push_back({t.start_s, t.end_s});
  }
  return groups;
}

MatchCounts score_segments(const std::vector<Segment>& segments,
                           const std::vector<TruthSpan>& truth, double tolerance_s, double fps) {
  const std::vector<TimeSpan> automatic = to_time_spans(segments, fps);
  MatchCounts total;
  for (const std::vector<TimeSpan>& manual : spans_by_annotator(truth)) {
    total += match_segments(manual, automatic, tolerance_s).counts;
  }
  return total;
}

bool matches_any(const std::vector<TimeSpan>& truth, const TimeSpan& span, double tolerance_s) {
  for (const TimeSpan& m : truth) {
    if (spans_match(m, span, tolerance_s)) return true;
  }
  return false;
}

MatchCounts score_method(const SegmentationMethod& method, const MethodParams& params,
                         const std::vector<EvalTake>& takes, double tolerance_s,
                         const MethodContext& context) {
  MatchCounts total;
  for (const EvalTake& t : takes) {
    const SegmentationInput input = input_of(t, context);
    total += score_segments(method.segment(input, params), t.truth, tolerance_s, t.tracks.fps);
  }
  return total;
}

MethodEvaluation evaluate_method(const SegmentationMethod& method, const MethodParams& params,
                                 const std::vector<EvalTake>& takes, double tolerance_s,
                                 const MethodContext& context) {
  MethodEvaluation ev;
  ev.method = method.name();
  ev.params = params;
  std::vector<double> scores;
  std::vector<std::uint8_t> positive;
  for (const EvalTake& t : takes) {
    const SegmentationInput input = input_of(t, context);
    const std::vector<Segment> segments = method.segment(input, params);
    TakeEvaluation te;
    te.take = t.path;
    te.segments = static_cast<int>(segments.size());
    te.manual_spans = static_cast<int>(t.truth.size());
    te.annotators = static_cast<int>(spans_by_annotator(t.truth).size());
    te.counts = score_segments(segments, t.truth, tolerance_s, t.tracks.fps);
    const double duration = take_duration_s(t.tracks);
    const std::vector<double> detected_boundaries =
        span_boundaries(to_time_spans(segments, t.tracks.fps), duration, tolerance_s);
    for (const std::vector<TimeSpan>& manual : spans_by_annotator(t.truth)) {
      te.boundary += score_boundaries(span_boundaries(manual, duration, tolerance_s), detected_boundaries, tolerance_s);
    }
    ev.boundary += te.boundary;
    if (!t.behaviours.empty()) {
      const std::vector<double> truth_b =
          span_boundaries(truth_time_spans(t.behaviours), duration, tolerance_s);
      te.has_behaviours = true;
      te.behaviour = score_boundaries(truth_b, detected_boundaries, tolerance_s);
      ev.has_behaviours = true;
      ev.behaviour += te.behaviour;
    }
    if (std::any_of(t.truth.begin(), t.truth.end(), [](const TruthSpan& s) { return !s.label.empty(); })) {
      std::vector<Segment> typed = segments;
      assign_motion_types(t.tracks, typed, context.motion_types);
      te.types = motion_type_purity(typed, t.tracks, t.truth);
      ev.types.segments += te.types.segments;
      ev.types.pure += te.types.pure;
      ev.types.types += te.types.types;
      ev.types.labels += te.types.labels;
    }
    ev.counts += te.counts;
    ev.segments += te.segments;

    const std::vector<TimeSpan> manual = truth_time_spans(t.truth);
    for (const ScoredPair& p : method.candidate_pairs(input, params)) {
      const TimeSpan span{p.start_frame30 / t.tracks.fps, p.end_frame30 / t.tracks.fps};
      const bool hit = matches_any(manual, span, tolerance_s);
      scores.push_back(p.score);
      positive.push_back(hit ? 1 : 0);
      ev.positive_pairs += hit ? 1 : 0;
    }
    ev.per_take.push_back(te);
  }
  ev.pairs = static_cast<int>(scores.size());
  ev.pair_auc =
      scores.empty() ? std::numeric_limits<double>::quiet_NaN() : roc_auc(scores, positive);
  return ev;
}

}  // namespace labanseg
