#include "labanseg/authoring/segmentation/motion_types.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labanseg {
namespace {

// The dimensions of pose_descriptors() a trajectory compares: positions and the pelvis's travel
// (which tells a walk), not the velocities (3 of every 6 per role). A type is the shape of a
// motion; its speed is the instance's Effort (a sudden and a sustained punch are one type).
std::vector<int> compared_dimensions(const PoseDescriptors& d) {
  std::vector<int> out;
  for (int j = 0; j < d.dimension; ++j) {
    if (j == d.dimension - 1 || (j % 6) < 3) out.push_back(j);
  }
  return out;
}

// The segment's compared dimensions at `samples` evenly spaced frames from its first to its
// last (linear interpolation), samples x dims.size().
std::vector<float> resampled(const PoseDescriptors& d, const std::vector<int>& dims, const Segment& s, int samples) {
  const int width = static_cast<int>(dims.size());
  const int last_frame = d.frames() - 1;
  std::vector<float> out(static_cast<std::size_t>(samples * width));
  const int a = std::clamp(s.start_frame30, 0, last_frame), b = std::clamp(s.end_frame30, 0, last_frame);
  for (int k = 0; k < samples; ++k) {
    const double t = samples > 1 ? a + (b - a) * static_cast<double>(k) / (samples - 1) : a;
    const int f0 = static_cast<int>(std::floor(t));
    const int f1 = std::min(f0 + 1, last_frame);
    const float u = static_cast<float>(t - f0);
    const float* x0 = &d.values[static_cast<std::size_t>(f0 * d.dimension)];
    const float* x1 = &d.values[static_cast<std::size_t>(f1 * d.dimension)];
    for (int j = 0; j < width; ++j) {
      const int dim = dims[static_cast<std::size_t>(j)];
      out[static_cast<std::size_t>(k * width + j)] = x0[dim] + (x1[dim] - x0[dim]) * u;
    }
  }
  return out;
}

// DTW over two samples x dim trajectories within a band, mean Euclidean cost per step.
double dtw(const std::vector<float>& x, const std::vector<float>& y, int samples, int dim, int band) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(static_cast<std::size_t>((samples + 1) * (samples + 1)), inf);
  std::vector<int> steps(cost.size(), 0);
  auto at = [&](int i, int j) { return static_cast<std::size_t>(i * (samples + 1) + j); };
  cost[at(0, 0)] = 0.0;
  for (int i = 1; i <= samples; ++i) {
    for (int j = std::max(1, i - band); j <= std::min(samples, i + band); ++j) {
      double c = 0.0;
      for (int k = 0; k < dim; ++k) {
        const double diff = double(x[static_cast<std::size_t>((i - 1) * dim + k)]) - y[static_cast<std::size_t>((j - 1) * dim + k)];
        c += diff * diff;
      }
      std::size_t from = at(i - 1, j - 1);
      if (cost[at(i - 1, j)] < cost[from]) from = at(i - 1, j);
      if (cost[at(i, j - 1)] < cost[from]) from = at(i, j - 1);
      cost[at(i, j)] = cost[from] + std::sqrt(c);
      steps[at(i, j)] = steps[from] + 1;
    }
  }
  return cost[at(samples, samples)] / std::max(1, steps[at(samples, samples)]);
}

}  // namespace

std::vector<double> segment_distances(const PoseDescriptors& descriptors, const std::vector<Segment>& segments,
                                      const MotionTypeOptions& options) {
  const int n = static_cast<int>(segments.size());
  const std::vector<int> dims = compared_dimensions(descriptors);
  std::vector<std::vector<float>> trajectories;
  for (const Segment& s : segments) trajectories.push_back(resampled(descriptors, dims, s, options.samples));
  std::vector<double> d(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double v = dtw(trajectories[static_cast<std::size_t>(i)], trajectories[static_cast<std::size_t>(j)],
                           options.samples, static_cast<int>(dims.size()), options.band);
      d[static_cast<std::size_t>(i * n + j)] = d[static_cast<std::size_t>(j * n + i)] = v;
    }
  }
  return d;
}

int assign_motion_types(const BodyTracks& tracks, std::vector<Segment>& segments, const MotionTypeOptions& options) {
  if (segments.empty() || tracks.frame_count() == 0) return 0;
  const PoseDescriptors descriptors = pose_descriptors(tracks);
  const int n = static_cast<int>(segments.size());
  TypeClusteringOptions clustering = options.clustering;
  clustering.merge_below = options.same_type_below;
  const TypeClustering c = cluster_types(segment_distances(descriptors, segments, options), n, clustering);
  for (int i = 0; i < n; ++i) {
    segments[static_cast<std::size_t>(i)].type = c.type[static_cast<std::size_t>(i)];
    segments[static_cast<std::size_t>(i)].type_similarity = c.similarity[static_cast<std::size_t>(i)];
  }
  return c.types();
}

}  // namespace labanseg
