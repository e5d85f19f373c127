#include "labanseg/authoring/evaluation/pair_auc.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace labanseg {

double roc_auc(const std::vector<double>& scores, const std::vector<std::uint8_t>& positive) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (scores.size() != positive.size()) return nan;
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Sum of the (mid-)ranks of the positives; a tie group shares its mean rank.
  double positive_rank_sum = 0.0;
  double n_pos = 0.0;
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i;
    while (j + 1 < order.size() && scores[order[j + 1]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks are 1-based
    for (std::size_t k = i; k <= j; ++k) {
      if (positive[order[k]] != 0) {
        positive_rank_sum += mid_rank;
        n_pos += 1.0;
      }
    }
    i = j + 1;
  }
  const double n_neg = static_cast<double>(scores.size()) - n_pos;
  if (n_pos == 0.0 || n_neg == 0.0) return nan;
  return (positive_rank_sum - n_pos * (n_pos + 1.0) / 2.0) / (n_pos * n_neg);
}

}  // namespace labanseg
