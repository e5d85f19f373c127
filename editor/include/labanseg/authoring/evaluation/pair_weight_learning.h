// Pair-score weights learned from truth (issue 19, docs/benchmark.md): a logistic regression of
// "this candidate pair matches a truth span" (both ends within the tolerance, any annotator) on
// `lma`'s standardised pair terms (lma_pair_samples), over the eligible candidates of every take
// of the given sources. Each source weighs alike, and within a source the matching and the
// other pairs weigh half each, so that a source of many candidates or rare matches does not
// decide the weights alone. L2-regularised, fitted by Newton's method.
#pragma once

#include <array>
#include <vector>

#include "labanseg/authoring/evaluation/benchmark_suite.h"
#include "labanseg/authoring/segmentation/pair_score.h"

namespace labanseg {

struct LearnedPairWeights {
  PairWeights weights{};  // by PairTerm; the score is their sum of weighted z-scores (log-odds)
  double bias = 0.0;      // log-odds of a pair whose terms are all at their take's mean
  int samples = 0;        // eligible candidate pairs
  int positives = 0;      // of them, matching a truth span
};

// `params` are `lma`'s (they decide the candidates and the gate); terms with `use[t]` false get
// weight 0 (the length term is an ablation of its own); `l2` is the penalty on the weights per
// unit of sample weight (each source weighs 1).
using PairTermMask = std::array<bool, kPairTermCount>;
LearnedPairWeights learn_pair_weights(const std::vector<LoadedSource>& sources, const MethodParams& params,
                                      const PairTermMask& use, double tolerance_s, const MethodContext& context,
                                      double l2 = 1e-3);

}  // namespace labanseg
