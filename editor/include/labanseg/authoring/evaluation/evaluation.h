// The evaluation harness (paper section 5.1; DESIGN.md "Evaluation"): runs a method on takes
// with ground truth and scores it the paper's way (Table 3: matched, unmatched in manual,
// unmatched in automatic, similarity), plus behaviour-level boundary recall/precision and the
// pair-AUC diagnostic. The CLI's `eval` and `tune` and the editor share it.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/evaluation/boundary_metrics.h"
#include "labanseg/authoring/evaluation/type_metrics.h"
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/motion_types.h"
#include "labanseg/authoring/segmentation/segment_matching.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

// A take with its ground truth, loaded once and scored by any number of methods.
struct EvalTake {
  std::string path;  // as given (reports name takes by it)
  Take take;
  BodyTracks tracks;
  std::vector<TruthSpan> truth;       // motion-level spans; each annotator's matched separately
  std::vector<TruthSpan> behaviours;  // behaviour-level spans, scored by boundaries; may be empty
};

// What every take's SegmentationInput shares besides the take itself.
struct MethodContext {
  const EffortModel* effort_model = nullptr;  // for the LMA methods; not owned; may be null
  int threads = 1;                            // worker threads a method may use
  MotionTypeOptions motion_types;             // how the segments are grouped for type purity
};

// Loads a take (load_take, its roles: those of the role-map file `roles_path` when not empty,
// the rest detected; make_body_tracks) and its truth files. An empty `behaviours_csv` (or "-")
// means none, and so does an empty `truth_csv` (or "-": a take with behaviour truth only).
// Throws InputError from the readers, and for missing roles (naming `roles_path`).
EvalTake load_eval_take(const std::string& take_path, const std::string& truth_csv,
                        const std::string& behaviours_csv = "", const std::string& roles_path = "");

// Truth spans grouped by annotator (files without an annotator column give one group), in
// order of first appearance.
std::vector<std::vector<TimeSpan>> spans_by_annotator(const std::vector<TruthSpan>& truth);

// Eq. 3 counts of `segments` (30 Hz frames) against `truth`: each annotator's spans are
// matched separately and the counts summed (so an automatic segment is counted once per
// annotator).
MatchCounts score_segments(const std::vector<Segment>& segments,
                           const std::vector<TruthSpan>& truth, double tolerance_s,
                           double fps = 30.0);

// True when `span` matches any of `truth` within the tolerance (spans_match): the label of a
// candidate pair for the pair AUC and for learning the pair weights.
bool matches_any(const std::vector<TimeSpan>& truth, const TimeSpan& span, double tolerance_s);

// Summed counts of `method` with `params` over every take (the tuner's objective).
MatchCounts score_method(const SegmentationMethod& method, const MethodParams& params,
                         const std::vector<EvalTake>& takes, double tolerance_s,
                         const MethodContext& context = {});

struct TakeEvaluation {
  std::string take;
  int segments = 0;  // automatic segments
  int manual_spans = 0;
  int annotators = 0;
  MatchCounts counts;
  // The motion truth scored by boundaries (boundary_metrics.h): every segment's start and end
  // against every span's, within the tolerance (boundary F1 beside Eq. 3).
  BoundaryCounts boundary;
  bool has_behaviours = false;
  BoundaryCounts behaviour;
  // The segments grouped into motion types (motion_types.h) against the truth's labels
  // (type_metrics.h); empty when the truth has no labels.
  TypePurity types;
};

struct MethodEvaluation {
  std::string method;
  MethodParams params;
  MatchCounts counts;  // summed over takes and annotators
  int segments = 0;    // automatic segments over all takes
  BoundaryCounts boundary;  // motion-truth boundaries, summed over takes
  bool has_behaviours = false;
  BoundaryCounts behaviour;  // summed over the takes that have behaviour truth
  TypePurity types;          // summed over the takes (segments, pure, types and labels each)
  // Pair AUC over every candidate pair of every take (pooled): does the method's score predict
  // that the pair matches some manual span (any annotator, within the tolerance)? NaN when the
  // method exposes no candidate pairs or the pairs are all of one class.
  double pair_auc = 0.0;
  int pairs = 0;
  int positive_pairs = 0;
  std::vector<TakeEvaluation> per_take;
};

// Runs and scores one method on every take.
MethodEvaluation evaluate_method(const SegmentationMethod& method, const MethodParams& params,
                                 const std::vector<EvalTake>& takes, double tolerance_s,
                                 const MethodContext& context = {});

}  // namespace labanseg
