#include "labanseg/authoring/segmentation/interval_decoder.h"

#include <algorithm>
#include <cmath>

#include "labanseg/runtime/interval_decoder.h"

namespace labanseg {

// The runtime's IntervalDecoder (the stream's decoder) over the whole take, committed only at
// the end (the offline optimum) or, with a commit delay, frame by frame as the stream commits:
// the same code the stream runs.
std::vector<int> best_interval_set(const std::vector<WeightedInterval>& intervals, int commit_delay_frames) {
  std::vector<int> order;
  order.reserve(intervals.size());
  int lo = 0, hi = -1;
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const WeightedInterval& w = intervals[i];
    if (w.first <= w.last && std::isfinite(w.weight) && w.weight > 0.0) {
      if (order.empty() || w.first < lo) lo = w.first;
      hi = std::max(hi, w.last);
      order.push_back(static_cast<int>(i));
    }
  }
  if (order.empty()) return {};
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    const WeightedInterval& a = intervals[static_cast<std::size_t>(x)];
    const WeightedInterval& b = intervals[static_cast<std::size_t>(y)];
    return a.last != b.last ? a.last < b.last : a.first < b.first;
  });
  IntervalDecoder decoder;
  (void)decoder.allocate(hi - lo + 2, static_cast<int>(order.size()));
  decoder.reset(lo);
  std::vector<DecodedInterval> chosen(order.size());
  std::vector<int> out;
  auto take_committed = [&](int n) {
    for (int k = 0; k < n; ++k) out.push_back(static_cast<int>(chosen[static_cast<std::size_t>(k)].tag));
  };
  std::size_t next = 0;  // intervals of `order` added so far
  auto add_ending_by = [&](int frame) {
    for (; next < order.size() && intervals[static_cast<std::size_t>(order[next])].last <= frame; ++next) {
      const WeightedInterval& w = intervals[static_cast<std::size_t>(order[next])];
      (void)decoder.add(DecodedInterval{w.first, w.last, w.weight, static_cast<std::uint32_t>(order[next])});
    }
  };
  if (commit_delay_frames >= 0) {
    for (int f = lo; f <= hi; ++f) {
      add_ending_by(f);
      decoder.close_until(f);
      take_committed(decoder.commit(f - commit_delay_frames, chosen.data(), static_cast<int>(chosen.size())));
    }
  }
  add_ending_by(hi);
  decoder.close_until(hi);
  take_committed(decoder.finish(chosen.data(), static_cast<int>(chosen.size())));
  return out;
}

}  // namespace labanseg
