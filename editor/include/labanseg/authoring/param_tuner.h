// Grid descent over a method's granularity parameters (paper 5.1: "optimized by a grid descent
// search on how similar the automatic segmentation is to manual segmentations").
//
// Coordinate descent, deterministic: starting from `start`, for each tuned ParamSpec in the
// method's order try value + step and value - step (clamped to [min, max], rounded to 1e-6);
// keep the better of the two when it beats the current score strictly (a tie between the two
// keeps + step). After a full pass without any improvement every step is halved; the descent
// stops when the steps fall below `min_step_fraction` of their initial value, or after
// `max_evaluations` objective evaluations. Parameters with `tuned == false` never move.
#pragma once

#include <functional>
#include <vector>

#include "labanseg/authoring/evaluation.h"
#include "labanseg/authoring/segmentation.h"

namespace labanseg {

struct TuneOptions {
  double tolerance_s = 0.5;   // matching tolerance of the objective
  int max_evaluations = 400;  // objective evaluations, including the start
  double min_step_fraction = 1.0 / 8.0;
};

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
