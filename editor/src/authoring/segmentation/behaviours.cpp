#include "labanseg/authoring/segmentation/behaviours.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labanseg/authoring/segmentation/activity_change.h"

namespace labanseg {
namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Types for the stretches [starts[i], starts[i + 1] - 1] (the last to n - 1), by the moments
// they share: every `step`-th frame's activity descriptor (what the body repeats around it) is a
// sample; two stretches are as far apart as their samples lie from their nearest samples in the
// other (the median, both ways, the larger). One activity repeats itself, so its scale is how
// far a sample lies from its nearest sample of the same stretch at least a window away.
TypeClustering type_stretches(const PoseDescriptors& activity, const std::vector<int>& starts, int n,
                              const BehaviourOptions& options) {
  const int m = static_cast<int>(starts.size());
  const int step = 3;
  std::vector<int> sample_frame, sample_stretch;
  for (int i = 0; i < m; ++i) {
    const int first = starts[static_cast<std::size_t>(i)];
    const int last = i + 1 < m ? starts[static_cast<std::size_t>(i) + 1] - 1 : n - 1;
    for (int f = first; f <= last; f += step) sample_frame.push_back(f), sample_stretch.push_back(i);
  }
  const std::size_t count = sample_frame.size();
  auto distance = [&](std::size_t a, std::size_t b) {
    return descriptor_distance(activity, sample_frame[a], sample_frame[b]);
  };
  // nearest[a][j]: sample a's nearest sample in stretch j (in its own stretch: at least a
  // window away in time, else infinity).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> nearest(count * static_cast<std::size_t>(m), inf);
  const int apart = std::max(options.activity_window_frames, step);
  for (std::size_t a = 0; a < count; ++a) {
    for (std::size_t b = 0; b < count; ++b) {
      if (sample_stretch[a] == sample_stretch[b] && std::abs(sample_frame[a] - sample_frame[b]) < apart) continue;
      double& slot = nearest[a * static_cast<std::size_t>(m) + static_cast<std::size_t>(sample_stretch[b])];
      slot = std::min(slot, distance(a, b));
    }
  }
  // Median over stretch i's samples of their nearest in stretch j.
  auto median_nearest = [&](int i, int j) {
    std::vector<double> v;
    for (std::size_t a = 0; a < count; ++a) {
      const double x = nearest[a * static_cast<std::size_t>(m) + static_cast<std::size_t>(j)];
      if (sample_stretch[a] == i && std::isfinite(x)) v.push_back(x);
    }
    return v.empty() ? inf : median_of(v);
  };
  std::vector<double> d(static_cast<std::size_t>(m * m), 0.0);
  double largest = 0.0;
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      const double v = std::max(median_nearest(i, j), median_nearest(j, i));
      d[static_cast<std::size_t>(i * m + j)] = d[static_cast<std::size_t>(j * m + i)] = v;
      if (std::isfinite(v)) largest = std::max(largest, v);
    }
  }
  for (double& v : d) {
    if (!std::isfinite(v)) v = largest;  // a stretch too short for a sample: as far as any
  }
  TypeClusteringOptions clustering = options.clustering;
  if (options.type_scale > 0.0) {
    std::vector<double> within;
    for (std::size_t a = 0; a < count; ++a) {
      const double x = nearest[a * static_cast<std::size_t>(m) + static_cast<std::size_t>(sample_stretch[a])];
      if (std::isfinite(x)) within.push_back(x);
    }
    // One cut for the take: the median over all stretches' samples.
    if (!within.empty()) clustering.merge_below = options.type_scale * median_of(within);
    // A pair's cut floored at the tighter of the two stretches' own scales: the pair's distance
    // is scaled by take cut / pair cut, so that the take's one cut decides it (for two single
    // stretches exactly; clusters compare the average of their scaled distances).
    if (options.pair_scale_floor && clustering.merge_below > 0.0) {
      std::vector<double> own(static_cast<std::size_t>(m));
      for (int i = 0; i < m; ++i) own[static_cast<std::size_t>(i)] = options.type_scale * median_nearest(i, i);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) {
          const double floor = std::min(own[static_cast<std::size_t>(i)], own[static_cast<std::size_t>(j)]);
          if (i != j && std::isfinite(floor) && floor > clustering.merge_below) {
            d[static_cast<std::size_t>(i * m + j)] *= clustering.merge_below / floor;
          }
        }
      }
    }
  }
  return cluster_types(d, m, clustering);
}

// Moves the boundary between `left` and `right` (neighbours of different types) within `reach`
// frames to where the frames around it are best told apart: each frame costs its distance to the
// nearest moment of the side it is given to, moments taken from each side's core (its frames
// farther than `reach` from the boundary, or all of it when it is shorter).
void refine_boundary(const PoseDescriptors& activity, int reach, Behaviour& left, Behaviour& right) {
  const int boundary = right.start_frame30;
  auto core = [&](int first, int last, bool left_side) {
    std::vector<int> frames;
    const int a = left_side ? first : std::min(last, boundary + reach);
    const int b = left_side ? std::max(first, boundary - 1 - reach) : last;
    for (int f = a; f <= b; f += 3) frames.push_back(f);
    return frames;
  };
  const std::vector<int> left_core = core(left.start_frame30, left.end_frame30, true);
  const std::vector<int> right_core = core(right.start_frame30, right.end_frame30, false);
  const int lo = std::max(left.start_frame30 + 1, boundary - reach);
  const int hi = std::min(right.end_frame30, boundary + reach);
  if (left_core.empty() || right_core.empty() || hi <= lo) return;
  auto nearest = [&](int f, const std::vector<int>& frames) {
    double best = std::numeric_limits<double>::infinity();
    for (int g : frames) best = std::min(best, descriptor_distance(activity, f, g));
    return best;
  };
  // cost(b) = sum of left distances over [lo, b) + right distances over [b, hi]. (Each side's
  // distances divided by its own scale did worse on the Bandai chains: 87.2 against 89.1 %.)
  std::vector<double> to_left, to_right;
  for (int f = lo; f <= hi; ++f) to_left.push_back(nearest(f, left_core)), to_right.push_back(nearest(f, right_core));
  double cost = 0.0;
  for (double r : to_right) cost += r;
  double best_cost = cost;
  int best = lo;
  for (int b = lo + 1; b <= hi; ++b) {
    cost += to_left[static_cast<std::size_t>(b - 1 - lo)] - to_right[static_cast<std::size_t>(b - 1 - lo)];
    if (cost < best_cost) best_cost = cost, best = b;
  }
  left.end_frame30 = best - 1;
  right.start_frame30 = best;
}

}  // namespace

BehaviourSegmentation find_behaviours(const BodyTracks& tracks, const BehaviourOptions& options) {
  BehaviourSegmentation out;
  const int n = tracks.frame_count();
  if (n == 0) return out;
  const PoseDescriptors d = pose_descriptors(tracks);
  out.novelty = activity_novelty(options.activity_window_frames > 0 ? activity_descriptors(d, options.activity_window_frames) : d,
                                 options.half_width_frames);
  std::vector<int> starts = {0};
  for (int p : novelty_peaks(out.novelty, options.peak_fraction, options.min_gap_frames)) starts.push_back(p);
  // Type the stretches once; neighbours of one type are one behaviour (the peak between them was
  // a change inside the activity), so they are joined, keeping their type (typing the joined
  // stretches again would join again, down to one behaviour).
  const PoseDescriptors activity = activity_descriptors(d, std::max(1, options.activity_window_frames));
  const TypeClustering types = type_stretches(activity, starts, n, options);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const int last = i + 1 < starts.size() ? starts[i + 1] - 1 : n - 1;
    if (!out.behaviours.empty() && out.behaviours.back().type == types.type[i]) {
      Behaviour& b = out.behaviours.back();
      const double before = b.end_frame30 - b.start_frame30 + 1, added = last - starts[i] + 1;
      b.type_similarity = (b.type_similarity * before + types.similarity[i] * added) / (before + added);
      b.end_frame30 = last;
      continue;
    }
    Behaviour b;
    b.start_frame30 = starts[i];
    b.end_frame30 = last;
    b.type = types.type[i];
    b.type_similarity = types.similarity[i];
    out.behaviours.push_back(b);
  }
  // A novelty peak marks where the change is clearest, which may be either edge of a transition;
  // each boundary then moves to where the two activities' own moments split the frames best.
  if (options.refine_frames > 0) {
    for (std::size_t k = 1; k < out.behaviours.size(); ++k) {
      refine_boundary(activity, options.refine_frames, out.behaviours[k - 1], out.behaviours[k]);
    }
  }
  out.types = types.types();
  return out;
}

}  // namespace labanseg
