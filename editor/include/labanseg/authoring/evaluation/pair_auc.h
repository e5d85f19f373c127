// The pair-AUC diagnostic (DESIGN.md "Where the paper does not carry over"): does a method's
// score of a candidate segment predict that the candidate matches a manual span?
#pragma once

#include <cstdint>
#include <vector>

namespace labanseg {

// ROC area under the curve of `scores` ranking the entries with `positive[i] != 0` above the
// others: the Mann-Whitney probability that a random positive outscores a random negative,
// ties counting one half. 0.5 = no information, 1 = perfect, 0 = perfectly inverted.
// Returns NaN when there is no positive or no negative (or the sizes differ).
double roc_auc(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive);

}  // namespace labanseg
