// Grid descent over a method's granularity parameters (paper 5.1: "optimized by a grid descent
// search on how similar the automatic segmentation is to manual segmentations").
//
// Deterministic, over the method's tuned ParamSpecs in their declared order:
// 1. Coordinate descent: try value + step and value - step (clamped to [min, max], rounded to
//    1e-6); keep the better of the two when it beats the current score strictly (a tie between
//    the two keeps + step). After a full pass without any improvement every step is halved; the
//    descent stops when the steps fall below `min_step_fraction` of their initial value.
// 2. Line sweep (TuneOptions::line_search): for each parameter in turn, every value of its grid
//    min, min + step, ..., max (at most kMaxLinePoints values: a longer grid is walked with a
//    proportionally wider stride) with the others held; move to the best value when it beats
//    the current score strictly (the lowest such value on a tie). When the sweep moved
//    anything, descend again from there, then sweep again. The similarity score is a step
//    function of most parameters: the descent's +-step moves see a plateau and stop, the sweep
//    looks across it (issue 6: `lma`'s select_threshold has a narrow peak at 3 behind a
//    flat 0-2.5). The sweep only accepts strict gains, so it never ends below the descent.
// Both stop after `max_evaluations` distinct objective evaluations. Parameters with
// `tuned == false` (unless named in TuneOptions::freed), and those named in TuneOptions::fixed,
// never move.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

struct TuneOptions {
  double tolerance_s = 0.5;   // matching tolerance of the objective
  int max_evaluations = 400;  // objective evaluations, including the start
  double min_step_fraction = 1.0 / 8.0;
  bool line_search = true;    // stage 2; false = the descent alone
  // Tuned parameters held at their start value anyway (an ablation row that keeps an option
  // off: `labanseg tune --fixed NAME,...`).
  std::vector<std::string> fixed;
  // Parameters not tuned by default that this run tunes (an ablation row that switches an
  // option on and lets the tuner set it: `labanseg tune --free NAME,...`).
  std::vector<std::string> freed;
};

constexpr int kMaxLinePoints = 32;  // values per parameter in one line-search sweep

struct TuneResult {
  MethodParams params;
  double score = 0.0;        // objective at `params`
  double start_score = 0.0;  // objective at the start
  int evaluations = 0;       // distinct parameter sets evaluated
};

// Maximises `objective` over `method`'s tuned parameters from `start` (a resolve_params result).
TuneResult tune_params(const SegmentationMethod& method, const MethodParams& start,
                       const std::function<double(const MethodParams&)>& objective,
                       const TuneOptions& options = {});

// Maximises the similarity score summed over `takes` (score_method).
TuneResult tune_method(const SegmentationMethod& method, const MethodParams& start,
                       const std::vector<EvalTake>& takes, const TuneOptions& options = {},
                       const MethodContext& context = {});

}  // namespace labanseg
