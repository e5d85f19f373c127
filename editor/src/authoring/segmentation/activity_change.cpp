#include "labanseg/authoring/segmentation/activity_change.h"

#include <algorithm>
#include <cmath>

namespace labanseg {
namespace {

// The roles a descriptor reads: the ends of the limbs, the elbows and knees that tell a raised
// arm from a stretched one, and the head (bows, nods).
std::vector<JointRole> descriptor_roles(const BodyTracks& tracks) {
  std::vector<JointRole> roles = {JointRole::kHead,       JointRole::kLeftElbow, JointRole::kLeftWrist,
                                  JointRole::kRightElbow, JointRole::kRightWrist};
  if (tracks.legs_mapped) {
    roles.insert(roles.end(), {JointRole::kLeftKnee, JointRole::kLeftAnkle, JointRole::kRightKnee,
                               JointRole::kRightAnkle});
  }
  return roles;
}

// The frame each frame reads: itself when valid, else the nearest earlier valid one (the first
// valid frame for leading invalid ones).
std::vector<int> held_frames(const BodyTracks& tracks) {
  const int n = tracks.frame_count();
  std::vector<int> held(static_cast<std::size_t>(n), 0);
  int first_valid = -1;
  for (int f = 0; f < n && first_valid < 0; ++f) {
    if (tracks.valid.empty() || tracks.valid[static_cast<std::size_t>(f)]) first_valid = f;
  }
  int last = first_valid < 0 ? 0 : first_valid;
  for (int f = 0; f < n; ++f) {
    if (tracks.valid.empty() || tracks.valid[static_cast<std::size_t>(f)]) last = f;
    held[static_cast<std::size_t>(f)] = last;
  }
  return held;
}


}  // namespace

double descriptor_distance(const PoseDescriptors& d, int a, int b) {
  const float* x = &d.values[static_cast<std::size_t>(a) * static_cast<std::size_t>(d.dimension)];
  const float* y = &d.values[static_cast<std::size_t>(b) * static_cast<std::size_t>(d.dimension)];
  double sum = 0.0;
  for (int k = 0; k < d.dimension; ++k) sum += double(x[k] - y[k]) * double(x[k] - y[k]);
  return std::sqrt(sum);
}

PoseDescriptors pose_descriptors(const BodyTracks& tracks) {
  const std::vector<JointRole> roles = descriptor_roles(tracks);
  const std::vector<int> held = held_frames(tracks);
  const int n = tracks.frame_count();
  PoseDescriptors d;
  d.dimension = static_cast<int>(roles.size()) * 6 + 1;
  d.values.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(d.dimension), 0.f);
  if (n == 0) return d;
  const float scale = tracks.body_scale_m > 0.f ? tracks.body_scale_m : 1.f;
  const float velocity_weight = static_cast<float>(kDescriptorVelocityS * tracks.fps * 0.5);  // central difference
  auto body = [&](int f, JointRole r) {
    const RolePose& p = tracks.body[static_cast<std::size_t>(held[static_cast<std::size_t>(std::clamp(f, 0, n - 1))])];
    return p[r] - p[JointRole::kPelvis];
  };
  auto pelvis = [&](int f) {
    return tracks.world[static_cast<std::size_t>(held[static_cast<std::size_t>(std::clamp(f, 0, n - 1))])]
                       [JointRole::kPelvis];
  };
  for (int f = 0; f < n; ++f) {
    float* out = &d.values[static_cast<std::size_t>(f) * static_cast<std::size_t>(d.dimension)];
    for (JointRole r : roles) {
      const Vec3f at = body(f, r);
      const Vec3f velocity = (body(f + 1, r) - body(f - 1, r)) * velocity_weight;
      *out++ = at.x, *out++ = at.y, *out++ = at.z;
      *out++ = velocity.x, *out++ = velocity.y, *out++ = velocity.z;
    }
    Vec3f travel = (pelvis(f + 1) - pelvis(f - 1)) * (velocity_weight / scale);
    travel.y = 0.f;
    *out = length(travel);
  }
  return d;
}

PoseDescriptors activity_descriptors(const PoseDescriptors& descriptors, int window_frames) {
  const int n = descriptors.frames(), dim = descriptors.dimension;
  PoseDescriptors out;
  out.dimension = 2 * dim;
  out.values.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(out.dimension), 0.f);
  if (n == 0) return out;
  // Prefix sums of values and squares (double: a long take's sums lose nothing).
  std::vector<double> sum(static_cast<std::size_t>((n + 1) * dim), 0.0), square(sum.size(), 0.0);
  for (int f = 0; f < n; ++f) {
    for (int k = 0; k < dim; ++k) {
      const double v = descriptors.values[static_cast<std::size_t>(f * dim + k)];
      sum[static_cast<std::size_t>((f + 1) * dim + k)] = sum[static_cast<std::size_t>(f * dim + k)] + v;
      square[static_cast<std::size_t>((f + 1) * dim + k)] = square[static_cast<std::size_t>(f * dim + k)] + v * v;
    }
  }
  const int half = std::max(0, window_frames / 2);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half), b = std::min(n - 1, f + half);
    const double count = b - a + 1;
    float* o = &out.values[static_cast<std::size_t>(f * out.dimension)];
    for (int k = 0; k < dim; ++k) {
      const double s = sum[static_cast<std::size_t>((b + 1) * dim + k)] - sum[static_cast<std::size_t>(a * dim + k)];
      const double q = square[static_cast<std::size_t>((b + 1) * dim + k)] - square[static_cast<std::size_t>(a * dim + k)];
      const double mean = s / count;
      o[k] = static_cast<float>(mean);
      o[dim + k] = static_cast<float>(std::sqrt(std::max(0.0, q / count - mean * mean)));
    }
  }
  return out;
}

std::vector<double> activity_novelty(const PoseDescriptors& descriptors, int half_width_frames) {
  const int n = descriptors.frames();
  const int h = half_width_frames;
  std::vector<double> novelty(static_cast<std::size_t>(n), 0.0);
  if (h < 1 || n < 2 * h + 1) return novelty;
  // Distances of every frame to the 2h - 1 frames after it: all the kernel reads.
  const int lags = 2 * h - 1;
  std::vector<double> similarity(static_cast<std::size_t>(n) * static_cast<std::size_t>(lags), 0.0);
  auto at = [&](int f, int lag) -> double& {
    return similarity[static_cast<std::size_t>(f) * static_cast<std::size_t>(lags) + static_cast<std::size_t>(lag - 1)];
  };
  std::vector<double> sample;
  for (int f = 0; f < n; ++f) {
    for (int lag = 1; lag <= lags && f + lag < n; ++lag) {
      at(f, lag) = descriptor_distance(descriptors, f, f + lag);
      if (f % 4 == 0) sample.push_back(at(f, lag));
    }
  }
  // The similarity's scale: the median distance of the frame pairs the kernel compares.
  std::nth_element(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(sample.size() / 2), sample.end());
  const double median = std::max(sample[sample.size() / 2], 1e-9);
  for (double& s : similarity) s = std::exp(-s / median);
  // Kernel weights for offsets -h..h-1 around the point (between frames i - 1 and i).
  std::vector<double> taper(static_cast<std::size_t>(2 * h));
  for (int k = 0; k < 2 * h; ++k) {
    const double x = (k - h + 0.5) / (0.5 * h);
    taper[static_cast<std::size_t>(k)] = std::exp(-x * x);
  }
  // The largest response: both sides wholly alike inside, wholly unlike across (the diagonal,
  // similarity 1 on either side, is left out: a still stretch is not a change).
  double largest = 0.0;
  for (int a = 0; a < 2 * h; ++a) {
    for (int b = a + 1; b < 2 * h; ++b) {
      if ((a < h) == (b < h)) largest += 2.0 * taper[static_cast<std::size_t>(a)] * taper[static_cast<std::size_t>(b)];
    }
  }
  for (int i = h; i + h <= n; ++i) {
    double sum = 0.0;
    for (int a = 0; a < 2 * h; ++a) {
      for (int b = a + 1; b < 2 * h; ++b) {
        const double s = at(i - h + a, b - a);
        const double w = 2.0 * taper[static_cast<std::size_t>(a)] * taper[static_cast<std::size_t>(b)];
        sum += (a < h) == (b < h) ? w * s : -w * s;
      }
    }
    novelty[static_cast<std::size_t>(i)] = std::max(0.0, sum / largest);
  }
  return novelty;
}

std::vector<int> novelty_peaks(const std::vector<double>& novelty, double fraction, int min_gap_frames) {
  const double top = novelty.empty() ? 0.0 : *std::max_element(novelty.begin(), novelty.end());
  if (top <= 0.0) return {};
  std::vector<int> maxima;
  for (std::size_t f = 1; f + 1 < novelty.size(); ++f) {
    if (novelty[f] >= novelty[f - 1] && novelty[f] > novelty[f + 1] && novelty[f] >= fraction * top) {
      maxima.push_back(static_cast<int>(f));
    }
  }
  std::stable_sort(maxima.begin(), maxima.end(), [&](int a, int b) {
    return novelty[static_cast<std::size_t>(a)] > novelty[static_cast<std::size_t>(b)];
  });
  std::vector<int> kept;
  for (int m : maxima) {
    const bool clear = std::all_of(kept.begin(), kept.end(), [&](int k) { return std::abs(k - m) >= min_gap_frames; });
    if (clear) kept.push_back(m);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace labanseg
