#include "labanseg/authoring/segmentation/interval_decoder.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

std::vector<int> best_interval_set(const std::vector<WeightedInterval>& intervals) {
  std::vector<int> order;
  order.reserve(intervals.size());
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const WeightedInterval& w = intervals[i];
    if (w.first <= w.last && std::isfinite(w.weight) && w.weight > 0.0) {
      order.push_back(static_cast<int>(i));
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    const WeightedInterval& a = intervals[static_cast<std::size_t>(x)];
    const WeightedInterval& b = intervals[static_cast<std::size_t>(y)];
    return a.last != b.last ? a.last < b.last : a.first < b.first;
  });
  const std::size_t n = order.size();
  std::vector<int> ends(n);
  for (std::size_t k = 0; k < n; ++k) ends[k] = intervals[static_cast<std::size_t>(order[k])].last;
  // best[k] = best total over the first k intervals (in `order`); take[k] = interval k-1 in it.
  std::vector<double> best(n + 1, 0.0);
  std::vector<char> take(n + 1, 0);
  std::vector<std::size_t> prev(n + 1, 0);
  for (std::size_t k = 1; k <= n; ++k) {
    const WeightedInterval& w = intervals[static_cast<std::size_t>(order[k - 1])];
    // Intervals ending at or before w.first are compatible; they are the first p in `order`
    // (ends sorted). Only those before k - 1 count (an interval with last <= first is w itself
    // only when first == last, which upper_bound over [0, k-1) excludes).
    const auto it = std::upper_bound(ends.begin(), ends.begin() + static_cast<std::ptrdiff_t>(k - 1), w.first);
    const std::size_t p = static_cast<std::size_t>(it - ends.begin());
    const double with = best[p] + w.weight;
    if (with > best[k - 1]) {
      best[k] = with;
      take[k] = 1;
      prev[k] = p;
    } else {
      best[k] = best[k - 1];
    }
  }
  std::vector<int> chosen;
  for (std::size_t k = n; k > 0;) {
    if (take[k]) {
      chosen.push_back(order[k - 1]);
      k = prev[k];
    } else {
      --k;
    }
  }
  std::reverse(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace labanseg
