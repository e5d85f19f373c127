// The kinematic feature bank: prepare() builds prefix sums and range-extremum tables of every
// per-frame signal; evaluate() reduces any frame range in O(1) per feature (feature_bank.h).
//
// [SECTION] Tables and range context
// [SECTION] Weighted sums under the five weightings
// [SECTION] Feature values (shared by evaluate and evaluate_selected)
// [SECTION] prepare
// [SECTION] evaluate, evaluate_selected
// [SECTION] Evaluation plans
//
// Weighted sums. With u = (t - f) / L over [f, l] (L = l - f) and h = f + floor(L/2):
//   rising  sum u s      = (S1 - f S0) / L                 S0 = sum s, S1 = sum t s over [f, l]
//   falling sum (1-u) s  = S0 - rising
//   middle  2 sum_[f,h] u s + 2 sum_(h,l] (1-u) s           (1-|2u-1| is 2u, then 2-2u)
//   edges   S0 - middle
// so every weighted sum needs S0, S1 over [f, l] and over [f, h]: four prefix differences.
// Squares (for std) and cross products (for displacement and path deviation) go the same way.
// Signals are centred by their mean over the padded track before summing, in double, so that
// E[s^2] - E[s]^2 does not cancel away the variance of a signal far from zero.
//
// Displacement from the start d(t) = p(t) - p0 and the squared distance from the chord
// e = p(l) - p0 expand into moments of p: with M1 = E_w[p], M2 = E_w[p p^T],
//   C = E_w[d d^T] = M2 - M1 p0^T - p0 M1^T + p0 p0^T,
//   E_w|d|^2 = trace C,   E_w[dist^2 from the chord line] = trace C - e^T C e / |e|^2.
// The maxima of |d| and of the distance from the chord depend on p0 and e in a way no table
// answers, so those 16 features scan the range.
#include "labanseg/runtime/feature_bank.h"

#include <algorithm>
#include <cmath>

#include "feature_bank_catalog.h"
#include "feature_bank_extrema.h"
#include "feature_bank_signals.h"

namespace labanseg {

using namespace feature_bank_detail;

namespace {

// [SECTION] Tables and range context

// A coordinate beyond this (body units) marks a frame as corrupt, like a NaN.
constexpr double kMaxCoordinate = 1e4;
// Squared chord length (units^2) below which the path deviation is the distance from p0.
constexpr double kMinChord2 = 1e-12;
// Prefix-sum row: per channel sum v, sum t v, sum v^2, sum t v^2 (v centred), then per point
// the cross products xy, xz, yz of centred positions, each as sum and sum t.
constexpr int kSumsPerChannel = 4;
constexpr int kCrossAt = kChannelCount * kSumsPerChannel;
constexpr int kCrossPerPoint = 6;
constexpr int kSumStride = kCrossAt + kCrossPerPoint * kPointCount;
constexpr int kPointStride = kPointCount * 3;
constexpr int kWindowCount = kWeightingCount + 1;  // edges has two windows; the 6th is its tail
constexpr int kUniform = static_cast<int>(FeatureWeighting::kUniform);
constexpr int kFalling = static_cast<int>(FeatureWeighting::kFalling);
constexpr int kRising = static_cast<int>(FeatureWeighting::kRising);
constexpr int kMiddle = static_cast<int>(FeatureWeighting::kMiddle);
constexpr int kEdges = static_cast<int>(FeatureWeighting::kEdges);

bool coordinate_ok(float c) {
  return std::isfinite(c) && std::fabs(c) <= kMaxCoordinate;
}
bool frame_valid(const LimbFrame& f) {
  for (const Vec3f& v : {f.proximal, f.middle, f.distal, f.head, f.pelvis}) {
    if (!coordinate_ok(v.x) || !coordinate_ok(v.y) || !coordinate_ok(v.z)) return false;
  }
  return true;
}

struct RangeSums {
  double whole0, whole1;  // sum s, sum t s over [f, l]
  double head0, head1;    // the same over [f, h]
};

// Everything one evaluate() call shares between features.
struct RangeContext {
  int f = 0, l = 0, h = 0;        // padded frame indices
  double L = 1.0;                 // l - f
  bool two_frames = false;        // L == 1: the middle weighting falls back to uniform
  double inv_L = 1.0;             // 1 / L
  double cancellation = 1;        // 1 + f / L: how much the t-weighted sums cancel
  const double* row_f = nullptr;  // prefix-sum rows f, h + 1, l + 1
  const double* row_h = nullptr;
  const double* row_l = nullptr;
  double weight_total[kWeightingCount] = {};
  double inv_weight_total[kWeightingCount] = {};
  int lo[kWindowCount] = {}, hi[kWindowCount] = {};  // max/min windows, inclusive
  // Tables.
  const double* points = nullptr;
  const double* offsets = nullptr;
  const double* extrema = nullptr;
  ExtremaLayout layout;
  // Chord of the range for every point: e = p(l) - p(f), |e|^2.
  double chord[kPointCount][3] = {};
  double chord2[kPointCount] = {};
};

RangeSums range_sums(const RangeContext& c, int k) {
  return {c.row_l[k] - c.row_f[k], c.row_l[k + 1] - c.row_f[k + 1], c.row_h[k] - c.row_f[k],
          c.row_h[k + 1] - c.row_f[k + 1]};
}

// [SECTION] Weighted sums under the five weightings

// The five weighted sums of one signal at once (uniform, falling, rising, middle, edges).
void weighted_all(const RangeSums& s, const RangeContext& c, double out[kWeightingCount]) {
  const double f = c.f;
  const double rising = (s.whole1 - f * s.whole0) * c.inv_L;
  const double head = (s.head1 - f * s.head0) * c.inv_L;  // sum over [f, h] of u s
  const double tail0 = s.whole0 - s.head0;
  const double tail1 = s.whole1 - s.head1;
  const double tail = tail0 - (tail1 - f * tail0) * c.inv_L;  // sum over (h, l] of (1-u) s
  const double middle = 2.0 * (head + tail);
  out[kUniform] = s.whole0;
  out[kFalling] = s.whole0 - rising;
  out[kRising] = rising;
  out[kMiddle] = c.two_frames ? s.whole0 : middle;  // all-zero weights: uniform
  out[kEdges] = s.whole0 - middle;
}

double weighted(const RangeSums& s, int w, const RangeContext& c) {
  double all[kWeightingCount];
  weighted_all(s, c, all);
  return all[w];
}

RangeContext make_context(int first_padded, int last_padded, const double* sums,
                          const double* points, const double* offsets, const double* extrema,
                          const ExtremaLayout& layout) {
  RangeContext c;
  c.f = first_padded;
  c.l = last_padded;
  const int L = c.l - c.f;
  c.L = L;
  c.h = c.f + L / 2;
  c.two_frames = L == 1;
  c.inv_L = 1.0 / c.L;
  c.cancellation = 1.0 + c.f * c.inv_L;
  c.row_f = sums + static_cast<std::size_t>(c.f) * kSumStride;
  c.row_h = sums + static_cast<std::size_t>(c.h + 1) * kSumStride;
  c.row_l = sums + static_cast<std::size_t>(c.l + 1) * kSumStride;
  // Sums of 1 and t in closed form (exact integers in double).
  const double n_whole = L + 1;
  const double n_head = c.h - c.f + 1;
  const RangeSums ones{n_whole, 0.5 * (c.f + c.l) * n_whole, n_head, 0.5 * (c.f + c.h) * n_head};
  weighted_all(ones, c, c.weight_total);
  for (int w = 0; w < kWeightingCount; ++w) c.inv_weight_total[w] = 1.0 / c.weight_total[w];
  // Windows where the weight is >= 0.5, as offsets k = t - f.
  c.lo[kUniform] = 0, c.hi[kUniform] = L;
  c.lo[kFalling] = 0, c.hi[kFalling] = L / 2;
  c.lo[kRising] = (L + 1) / 2, c.hi[kRising] = L;
  c.lo[kMiddle] = (L + 3) / 4, c.hi[kMiddle] = 3 * L / 4;
  if (c.two_frames) c.lo[kMiddle] = 0, c.hi[kMiddle] = L;
  c.lo[kEdges] = 0, c.hi[kEdges] = L / 4;
  c.lo[kEdges + 1] = (3 * L + 3) / 4, c.hi[kEdges + 1] = L;
  for (int k = 0; k < kWindowCount; ++k) c.lo[k] += c.f, c.hi[k] += c.f;
  c.points = points;
  c.offsets = offsets;
  c.extrema = extrema;
  c.layout = layout;
  const double* pf = points + static_cast<std::size_t>(c.f) * kPointStride;
  const double* pl = points + static_cast<std::size_t>(c.l) * kPointStride;
  for (int p = 0; p < kPointCount; ++p) {
    double e2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      c.chord[p][a] = pl[3 * p + a] - pf[3 * p + a];
      e2 += c.chord[p][a] * c.chord[p][a];
    }
    c.chord2[p] = e2;
  }
  return c;
}

// [SECTION] Feature values (shared by evaluate and evaluate_selected)

constexpr double kSecondsPerFrame = 1.0 / kFramesPerSecond;

// The one-pass variance E[s^2] - E[s]^2 carries rounding from two sources: the cancellation
// itself (~1e-16 E[s^2]) and the prefix differences, whose error grows with the sum of
// squares before the range and, for the t-weighted sums, with first/length. Below that
// estimate a variance is rounding, and its square root would turn an exact zero (one frame
// carrying all the weight) into noise; it is reported as 0. For a 20-frame range late in a
// 1,000-frame track this floor is a std of about 2e-6 of the signal's rms.
struct ChannelStats {
  double s, q;      // weighted sum and weighted sum of squares (centred values)
  double w, inv_w;  // weight total and its reciprocal
  double q_prefix;  // sum of squares over frames [0, last], for the rounding estimate
};

double moment_value(const ChannelStats& st, double offset, double cancellation,
                    FeatureReduction r) {
  const double mean = st.s * st.inv_w;
  switch (r) {
    case FeatureReduction::kMean:
      return mean + offset;
    case FeatureReduction::kSum:
      return (st.s + offset * st.w) * kSecondsPerFrame;
    default: {  // kStd
      const double square_mean = st.q * st.inv_w;
      const double variance = square_mean - mean * mean;
      const double rounding = (1e-12 * st.q + 1e-15 * st.q_prefix * cancellation) * st.inv_w;
      return variance > rounding ? std::sqrt(variance) : 0.0;
    }
  }
}

// Max and min of a channel over weighting w's window(s).
void window_extrema(const RangeContext& c, int channel, int w, double& mx, double& mn) {
  channel_extrema(c.layout, c.extrema, channel, c.lo[w], c.hi[w], mx, mn);
  if (w == kEdges) {
    double mx2, mn2;
    channel_extrema(c.layout, c.extrema, channel, c.lo[kEdges + 1], c.hi[kEdges + 1], mx2, mn2);
    mx = std::max(mx, mx2);
    mn = std::min(mn, mn2);
  }
}

// p(first) of point p in the centred coordinates of its position channels (for moments).
double start_centred(const RangeContext& c, int p, int axis) {
  return c.points[static_cast<std::size_t>(c.f) * kPointStride + 3 * p + axis] -
         c.offsets[point_channel(p, kPositionSlot + axis)];
}
// p(first) as the extremum tables store it (the same double as points_).
double stored_start(const RangeContext& c, int p, int axis) {
  return stored_value(c.layout, c.extrema, c.f, point_channel(p, kPositionSlot + axis));
}

// Mean or sum of p_axis(t) - p_axis(first) under weighting w.
double displacement_value(const RangeContext& c, int p, int axis, int w, FeatureReduction r) {
  const int k = point_channel(p, kPositionSlot + axis) * kSumsPerChannel;
  const double s = weighted(range_sums(c, k), w, c);
  const double p0 = start_centred(c, p, axis);
  return r == FeatureReduction::kMean ? s * c.inv_weight_total[w] - p0
                                      : (s - p0 * c.weight_total[w]) * kSecondsPerFrame;
}

// E_w|d|^2 and E_w[squared distance from the chord] under every weighting.
struct SquaredMoments {
  double displacement2, deviation2, weight_total;
};
// Only the weightings in `mask` (bit w) are written.
void squared_moments(const RangeContext& c, int p, SquaredMoments out[kWeightingCount],
                     int mask = (1 << kWeightingCount) - 1) {
  // Weighted sums of x, y, z, x^2, y^2, z^2, xy, xz, yz (centred), each under 5 weightings.
  double m1[3][kWeightingCount], m2[3][3][kWeightingCount];
  double p0[3];
  for (int a = 0; a < 3; ++a) {
    const int k = point_channel(p, kPositionSlot + a) * kSumsPerChannel;
    weighted_all(range_sums(c, k), c, m1[a]);
    weighted_all(range_sums(c, k + 2), c, m2[a][a]);
    p0[a] = start_centred(c, p, a);
  }
  const int x = kCrossAt + kCrossPerPoint * p;
  weighted_all(range_sums(c, x + 0), c, m2[0][1]);
  weighted_all(range_sums(c, x + 2), c, m2[0][2]);
  weighted_all(range_sums(c, x + 4), c, m2[1][2]);
  for (int w = 0; w < kWeightingCount; ++w) {
    if ((mask >> w & 1) == 0) continue;
    const double iw = c.inv_weight_total[w];
    double mean[3], cov[3][3];
    for (int a = 0; a < 3; ++a) mean[a] = m1[a][w] * iw;
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        cov[a][b] = cov[b][a] =
            m2[a][b][w] * iw - mean[a] * p0[b] - p0[a] * mean[b] + p0[a] * p0[b];
      }
    }
    const double trace = cov[0][0] + cov[1][1] + cov[2][2];
    double deviation2 = trace;
    if (c.chord2[p] > kMinChord2) {
      const double* e = c.chord[p];
      double ece = 0.0;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) ece += e[a] * cov[a][b] * e[b];
      }
      deviation2 = trace - ece / c.chord2[p];
    }
    out[w] = {std::max(0.0, trace), std::max(0.0, deviation2), c.weight_total[w]};
  }
}

double squared_value(double mean, double weight_total, FeatureReduction r) {
  return r == FeatureReduction::kMean ? mean : mean * weight_total * kSecondsPerFrame;
}

// Max over the range of |d(t)| and of the distance from the chord: O(l - f).
void scan_maxima(const RangeContext& c, int p, double& displacement_max, double& deviation_max) {
  const double* p0 = c.points + static_cast<std::size_t>(c.f) * kPointStride + 3 * p;
  const double* e = c.chord[p];
  const bool line = c.chord2[p] > kMinChord2;
  const double inv_e2 = line ? 1.0 / c.chord2[p] : 0.0;
  double d2_max = 0.0, dev2_max = 0.0;
  for (int t = c.f; t <= c.l; ++t) {
    const double* pt = c.points + static_cast<std::size_t>(t) * kPointStride + 3 * p;
    const double dx = pt[0] - p0[0], dy = pt[1] - p0[1], dz = pt[2] - p0[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double along = dx * e[0] + dy * e[1] + dz * e[2];
    d2_max = std::max(d2_max, d2);
    dev2_max = std::max(dev2_max, d2 - along * along * inv_e2);
  }
  displacement_max = std::sqrt(d2_max);
  deviation_max = std::sqrt(std::max(0.0, dev2_max));
}

double feature_value(const CatalogEntry& e, const RangeContext& c) {
  const int w = static_cast<int>(e.spec.weighting);
  const FeatureReduction r = e.spec.reduction;
  switch (e.kind) {
    case FeatureKind::kMoment: {
      const int k = e.channel * kSumsPerChannel;
      const bool std_dev = r == FeatureReduction::kStd;
      const ChannelStats st{weighted(range_sums(c, k), w, c),
                            std_dev ? weighted(range_sums(c, k + 2), w, c) : 0.0, c.weight_total[w],
                            c.inv_weight_total[w], c.row_l[k + 2]};
      return moment_value(st, c.offsets[e.channel], c.cancellation, r);
    }
    case FeatureKind::kExtremum: {
      double mx, mn;
      window_extrema(c, e.channel, w, mx, mn);
      return r == FeatureReduction::kMax ? mx : mn;
    }
    case FeatureKind::kDisplacement:
      return displacement_value(c, e.point, e.axis, w, r);
    case FeatureKind::kDisplacementExtremum: {
      double mx, mn;
      window_extrema(c, point_channel(e.point, kPositionSlot + e.axis), w, mx, mn);
      return (r == FeatureReduction::kMax ? mx : mn) - stored_start(c, e.point, e.axis);
    }
    case FeatureKind::kDisplacementSquared:
    case FeatureKind::kDeviationSquared: {
      SquaredMoments m[kWeightingCount];
      squared_moments(c, e.point, m);
      return squared_value(
          e.kind == FeatureKind::kDisplacementSquared ? m[w].displacement2 : m[w].deviation2,
          m[w].weight_total, r);
    }
    case FeatureKind::kDisplacementMax:
    case FeatureKind::kDeviationMax: {
      double displacement_max, deviation_max;
      scan_maxima(c, e.point, displacement_max, deviation_max);
      return e.kind == FeatureKind::kDisplacementMax ? displacement_max : deviation_max;
    }
  }
  return 0.0;
}

// Window extrema of every channel for every weighting (edges merged), for evaluate().
struct AllExtrema {
  double max[kWeightingCount][kChannelCount];
  double min[kWeightingCount][kChannelCount];
};
void all_window_extrema(const RangeContext& c, AllExtrema& out) {
  for (int w = 0; w < kWeightingCount; ++w) {
    all_extrema(c.layout, c.extrema, c.lo[w], c.hi[w], out.max[w], out.min[w]);
  }
  double tail_max[kChannelCount], tail_min[kChannelCount];
  all_extrema(c.layout, c.extrema, c.lo[kEdges + 1], c.hi[kEdges + 1], tail_max, tail_min);
  for (int ch = 0; ch < kChannelCount; ++ch) {
    out.max[kEdges][ch] = std::max(out.max[kEdges][ch], tail_max[ch]);
    out.min[kEdges][ch] = std::min(out.min[kEdges][ch], tail_min[ch]);
  }
}

// The 25 features of one channel, in catalogue order.
float* write_channel(const RangeContext& c, const AllExtrema& ex, int channel, float* out) {
  const int k = channel * kSumsPerChannel;
  double sum[kWeightingCount], square[kWeightingCount];
  weighted_all(range_sums(c, k), c, sum);
  weighted_all(range_sums(c, k + 2), c, square);
  const double offset = c.offsets[channel];
  for (int w = 0; w < kWeightingCount; ++w) {
    const ChannelStats st{sum[w], square[w], c.weight_total[w], c.inv_weight_total[w],
                          c.row_l[k + 2]};
    *out++ = static_cast<float>(moment_value(st, offset, c.cancellation, FeatureReduction::kMean));
    *out++ = static_cast<float>(moment_value(st, offset, c.cancellation, FeatureReduction::kSum));
    *out++ = static_cast<float>(moment_value(st, offset, c.cancellation, FeatureReduction::kStd));
    *out++ = static_cast<float>(ex.max[w][channel]);
    *out++ = static_cast<float>(ex.min[w][channel]);
  }
  return out;
}

// The 82 range-dependent features of point p, in catalogue order.
float* write_range(const RangeContext& c, const AllExtrema& ex, int p, float* out) {
  for (int a = 0; a < 3; ++a) {
    const int channel = point_channel(p, kPositionSlot + a);
    const double p0 = stored_start(c, p, a);
    for (int w = 0; w < kWeightingCount; ++w) {
      *out++ = static_cast<float>(displacement_value(c, p, a, w, FeatureReduction::kMean));
      *out++ = static_cast<float>(displacement_value(c, p, a, w, FeatureReduction::kSum));
      *out++ = static_cast<float>(ex.max[w][channel] - p0);
      *out++ = static_cast<float>(ex.min[w][channel] - p0);
    }
  }
  SquaredMoments m[kWeightingCount];
  squared_moments(c, p, m);
  double displacement_max, deviation_max;
  scan_maxima(c, p, displacement_max, deviation_max);
  for (int w = 0; w < kWeightingCount; ++w) {
    *out++ = static_cast<float>(
        squared_value(m[w].displacement2, m[w].weight_total, FeatureReduction::kMean));
    *out++ = static_cast<float>(
        squared_value(m[w].displacement2, m[w].weight_total, FeatureReduction::kSum));
  }
  *out++ = static_cast<float>(displacement_max);
  for (int w = 0; w < kWeightingCount; ++w) {
    *out++ = static_cast<float>(
        squared_value(m[w].deviation2, m[w].weight_total, FeatureReduction::kMean));
    *out++ = static_cast<float>(
        squared_value(m[w].deviation2, m[w].weight_total, FeatureReduction::kSum));
  }
  *out++ = static_cast<float>(deviation_max);
  return out;
}

}  // namespace

// [SECTION] prepare

Status FeatureBank::prepare(Span<const LimbFrame> track, int pad_frames) {
  frame_count_ = 0;
  pad_frames_ = 0;
  storage_.clear();
  sums_.clear();
  points_.clear();
  offsets_.clear();
  const int n = static_cast<int>(std::min<std::size_t>(track.size(), kMaxTrackFrames + 1));
  if (n == 0 || n > kMaxTrackFrames || pad_frames < 0 || pad_frames > kMaxPadFrames) {
    return Status::kInvalidArgument;
  }
  int first_valid = 0;
  while (first_valid < n && !frame_valid(track[static_cast<std::size_t>(first_valid)]))
    ++first_valid;
  if (first_valid == n) return Status::kInvalidArgument;
  (void)feature_catalog();  // built here, never inside evaluate()

  // Repair (hold the previous valid frame) and pad (hold the end frames).
  const int frames = n + 2 * pad_frames;
  std::vector<LimbFrame>& padded = padded_;
  padded.resize(static_cast<std::size_t>(frames));
  LimbFrame hold = track[static_cast<std::size_t>(first_valid)];
  for (int t = 0; t < n; ++t) {
    const LimbFrame& f = track[static_cast<std::size_t>(t)];
    if (frame_valid(f)) hold = f;
    padded[static_cast<std::size_t>(pad_frames + t)] = hold;
  }
  for (int t = 0; t < pad_frames; ++t) {
    padded[static_cast<std::size_t>(t)] = padded[static_cast<std::size_t>(pad_frames)];
    padded[static_cast<std::size_t>(pad_frames + n + t)] =
        padded[static_cast<std::size_t>(pad_frames + n - 1)];
  }

  const std::size_t fcount = static_cast<std::size_t>(frames);
  points_.resize(fcount * kPointStride);
  Table& values = values_;
  values.resize(fcount * kChannelCount);
  signal_scratch_.resize(signal_scratch_size(frames));
  compute_signals(Span<const LimbFrame>(padded), points_.data(), values.data(),
                  signal_scratch_.data());

  offsets_.assign(kChannelCount, 0.0);
  for (std::size_t t = 0; t < fcount; ++t) {
    for (int ch = 0; ch < kChannelCount; ++ch) offsets_[ch] += values[t * kChannelCount + ch];
  }
  for (double& o : offsets_) o /= static_cast<double>(frames);

  sums_.assign((fcount + 1) * kSumStride, 0.0);
  for (std::size_t t = 0; t < fcount; ++t) {
    const double time = static_cast<double>(t);
    const double* v = values.data() + t * kChannelCount;
    const double* prev = sums_.data() + t * kSumStride;
    double* row = sums_.data() + (t + 1) * kSumStride;
    for (int ch = 0; ch < kChannelCount; ++ch) {
      const double s = v[ch] - offsets_[ch];
      double* r = row + ch * kSumsPerChannel;
      const double* q = prev + ch * kSumsPerChannel;
      r[0] = q[0] + s;
      r[1] = q[1] + time * s;
      r[2] = q[2] + s * s;
      r[3] = q[3] + time * s * s;
    }
    for (int p = 0; p < kPointCount; ++p) {
      double c[3];
      for (int a = 0; a < 3; ++a) {
        const int ch = point_channel(p, kPositionSlot + a);
        c[a] = v[ch] - offsets_[ch];
      }
      const double products[3] = {c[0] * c[1], c[0] * c[2], c[1] * c[2]};
      double* r = row + kCrossAt + kCrossPerPoint * p;
      const double* q = prev + kCrossAt + kCrossPerPoint * p;
      for (int k = 0; k < 3; ++k) {
        r[2 * k] = q[2 * k] + products[k];
        r[2 * k + 1] = q[2 * k + 1] + time * products[k];
      }
    }
  }

  const ExtremaLayout layout = extrema_layout(frames, kChannelCount);
  storage_.assign(layout.size(), 0.0);
  build_extrema(layout, values.data(), storage_.data());

  frame_count_ = n;
  pad_frames_ = pad_frames;
  return Status::kOk;
}

// [SECTION] evaluate, evaluate_selected

bool FeatureBank::range_ok(int first, int last) const {
  return frame_count_ > 0 && first >= -pad_frames_ && last <= frame_count_ - 1 + pad_frames_ &&
         last - first >= 1;
}

Status FeatureBank::evaluate(int first, int last, Span<float> out) const {
  if (out.size() != static_cast<std::size_t>(kFeatureCount) || !range_ok(first, last)) {
    return Status::kInvalidArgument;
  }
  const int frames = frame_count_ + 2 * pad_frames_;
  const RangeContext c =
      make_context(first + pad_frames_, last + pad_frames_, sums_.data(), points_.data(),
                   offsets_.data(), storage_.data(), extrema_layout(frames, kChannelCount));
  AllExtrema ex;
  all_window_extrema(c, ex);
  float* o = out.data();
  for (int p = 0; p < kPointCount; ++p) {
    for (int slot = 0; slot < kPointChannels; ++slot)
      o = write_channel(c, ex, point_channel(p, slot), o);
    o = write_range(c, ex, p, o);
  }
  for (int k = 0; k < kLimbChannels; ++k) o = write_channel(c, ex, limb_channel(k), o);
  return Status::kOk;
}

Status FeatureBank::evaluate_selected(int first, int last, Span<const int> feature_indices,
                                      Span<float> out) const {
  if (out.size() != feature_indices.size() || !range_ok(first, last))
    return Status::kInvalidArgument;
  for (int index : feature_indices) {
    if (index < 0 || index >= kFeatureCount) return Status::kInvalidArgument;
  }
  const int frames = frame_count_ + 2 * pad_frames_;
  const RangeContext c =
      make_context(first + pad_frames_, last + pad_frames_, sums_.data(), points_.data(),
                   offsets_.data(), storage_.data(), extrema_layout(frames, kChannelCount));
  const std::vector<CatalogEntry>& catalog = feature_catalog();
  for (std::size_t k = 0; k < feature_indices.size(); ++k) {
    out[k] =
        static_cast<float>(feature_value(catalog[static_cast<std::size_t>(feature_indices[k])], c));
  }
  return Status::kOk;
}


// [SECTION] Evaluation plans
//
// FeaturePlan encodings (int32 sequences):
//   moments_: per channel  channel | n_mean | n_sum | n_std | (weighting, out) x (the means,
//             then the sums, then the stds)
//   extrema_: per weighting  weighting | n | n x (channel, out of max or -1, out of min or -1,
//             1 when the start value is subtracted (displacement extremum) else 0)
//   points_:  per point  point | n | weightings of its squared features (bit mask)
//             | n x (feature index, out)   (displacement, squared, scans)
//   copies_:  (from, to) pairs: a repeated index is computed once, at its first position
// Groups are in ascending channel / weighting / point order, entries in feature_indices order.

namespace {

constexpr int kExtremumEntry = 4;

}  // namespace

Status FeaturePlan::build(Span<const int> feature_indices) {
  moments_.clear();
  extrema_.clear();
  points_.clear();
  copies_.clear();
  size_ = 0;
  for (int index : feature_indices) {
    if (index < 0 || index >= kFeatureCount) return Status::kInvalidArgument;
  }
  std::vector<std::int32_t> first_at(kFeatureCount, -1);
  const std::vector<CatalogEntry>& catalog = feature_catalog();
  struct Extremum {
    int channel, out_max, out_min, start;
  };
  // Per channel and reduction (mean, sum, std): (weighting, out) pairs.
  std::vector<std::vector<std::int32_t>> moment_ops(kChannelCount * 3);
  std::vector<std::vector<Extremum>> extremum_ops(kWeightingCount);
  std::vector<std::vector<std::int32_t>> point_ops(kPointCount);
  for (std::size_t k = 0; k < feature_indices.size(); ++k) {
    const CatalogEntry& e = catalog[static_cast<std::size_t>(feature_indices[k])];
    const int out = static_cast<int>(k);
    std::int32_t& first = first_at[static_cast<std::size_t>(feature_indices[k])];
    if (first >= 0) {
      copies_.insert(copies_.end(), {first, out});
      continue;
    }
    first = out;
    const int w = static_cast<int>(e.spec.weighting);
    const int r = static_cast<int>(e.spec.reduction);
    switch (e.kind) {
      case FeatureKind::kMoment: {
        std::vector<std::int32_t>& ops = moment_ops[static_cast<std::size_t>(e.channel * 3 + r)];
        ops.push_back(w);
        ops.push_back(out);
        break;
      }
      case FeatureKind::kExtremum:
      case FeatureKind::kDisplacementExtremum: {
        const bool displacement = e.kind == FeatureKind::kDisplacementExtremum;
        const int channel =
            displacement ? point_channel(e.point, kPositionSlot + e.axis) : e.channel;
        const bool is_max = e.spec.reduction == FeatureReduction::kMax;
        std::vector<Extremum>& ops = extremum_ops[static_cast<std::size_t>(w)];
        // Max and min of one channel and window share an entry.
        auto it = std::find_if(ops.begin(), ops.end(), [&](const Extremum& x) {
          return x.channel == channel && x.start == (displacement ? 1 : 0) &&
                 (is_max ? x.out_max : x.out_min) < 0;
        });
        if (it == ops.end()) {
          ops.push_back({channel, -1, -1, displacement ? 1 : 0});
          it = ops.end() - 1;
        }
        (is_max ? it->out_max : it->out_min) = out;
        break;
      }
      default:
        point_ops[static_cast<std::size_t>(e.point)].push_back(feature_indices[k]);
        point_ops[static_cast<std::size_t>(e.point)].push_back(out);
        break;
    }
  }
  for (int ch = 0; ch < kChannelCount; ++ch) {
    const std::vector<std::int32_t>* ops = &moment_ops[static_cast<std::size_t>(ch * 3)];
    if (ops[0].empty() && ops[1].empty() && ops[2].empty()) continue;
    moments_.insert(moments_.end(), {ch, static_cast<std::int32_t>(ops[0].size() / 2),
                                     static_cast<std::int32_t>(ops[1].size() / 2),
                                     static_cast<std::int32_t>(ops[2].size() / 2)});
    for (int r = 0; r < 3; ++r) moments_.insert(moments_.end(), ops[r].begin(), ops[r].end());
  }
  for (int w = 0; w < kWeightingCount; ++w) {
    const std::vector<Extremum>& ops = extremum_ops[static_cast<std::size_t>(w)];
    if (ops.empty()) continue;
    extrema_.insert(extrema_.end(), {w, static_cast<std::int32_t>(ops.size())});
    for (const Extremum& x : ops)
      extrema_.insert(extrema_.end(), {x.channel, x.out_max, x.out_min, x.start});
  }
  for (int p = 0; p < kPointCount; ++p) {
    const std::vector<std::int32_t>& ops = point_ops[static_cast<std::size_t>(p)];
    if (ops.empty()) continue;
    int mask = 0;
    for (std::size_t q = 0; q < ops.size(); q += 2) {
      const CatalogEntry& e = catalog[static_cast<std::size_t>(ops[q])];
      if (e.kind == FeatureKind::kDisplacementSquared || e.kind == FeatureKind::kDeviationSquared)
        mask |= 1 << static_cast<int>(e.spec.weighting);
    }
    points_.insert(points_.end(), {p, static_cast<std::int32_t>(ops.size() / 2), mask});
    points_.insert(points_.end(), ops.begin(), ops.end());
  }
  size_ = feature_indices.size();
  return Status::kOk;
}

Status FeatureBank::evaluate_plan(int first, int last, const FeaturePlan& plan,
                                  Span<float> out) const {
  if (out.size() != plan.size() || !range_ok(first, last)) return Status::kInvalidArgument;
  const int frames = frame_count_ + 2 * pad_frames_;
  const RangeContext c =
      make_context(first + pad_frames_, last + pad_frames_, sums_.data(), points_.data(),
                   offsets_.data(), storage_.data(), extrema_layout(frames, kChannelCount));
  float* o = out.data();

  // Moments: a channel's prefix sums are read once for all of its weightings and reductions.
  for (const std::int32_t *m = plan.moments_.data(), *end = m + plan.moments_.size(); m < end;) {
    const int channel = m[0];
    const int means = m[1], sums = m[2], stds = m[3];
    m += 4;
    const int k = channel * kSumsPerChannel;
    double sum[kWeightingCount];
    weighted_all(range_sums(c, k), c, sum);
    const double offset = c.offsets[channel];
    // The expressions of moment_value(), one reduction at a time.
    for (int q = 0; q < means; ++q, m += 2) {
      o[m[1]] = static_cast<float>(sum[m[0]] * c.inv_weight_total[m[0]] + offset);
    }
    for (int q = 0; q < sums; ++q, m += 2) {
      o[m[1]] = static_cast<float>((sum[m[0]] + offset * c.weight_total[m[0]]) * kSecondsPerFrame);
    }
    if (stds > 0) {
      double square[kWeightingCount];
      weighted_all(range_sums(c, k + 2), c, square);
      const double q_prefix = c.row_l[k + 2];
      for (int q = 0; q < stds; ++q, m += 2) {
        const int w = m[0];
        const ChannelStats st{sum[w], square[w], c.weight_total[w], c.inv_weight_total[w], q_prefix};
        o[m[1]] = static_cast<float>(moment_value(st, offset, c.cancellation, FeatureReduction::kStd));
      }
    }
  }

  // Extrema: a window's block decomposition is computed once for all of its channels; only the
  // wanted one of max and min is looked up.
  for (const std::int32_t *x = plan.extrema_.data(), *end = x + plan.extrema_.size(); x < end;) {
    const int w = x[0];
    const int count = x[1];
    x += 2;
    const WindowQuery q = window_query(c.lo[w], c.hi[w]);
    const WindowQuery tail = w == kEdges ? window_query(c.lo[kEdges + 1], c.hi[kEdges + 1]) : q;
    for (int e = 0; e < count; ++e, x += kExtremumEntry) {
      double mx = 0.0, mn = 0.0;
      if (x[1] >= 0 && x[2] >= 0) {
        query_extrema(c.layout, c.extrema, q, x[0], mx, mn);
      } else if (x[1] >= 0) {
        mx = query_extremum<true>(c.layout, c.extrema, q, x[0]);
      } else {
        mn = query_extremum<false>(c.layout, c.extrema, q, x[0]);
      }
      if (w == kEdges) {
        if (x[1] >= 0) mx = std::max(mx, query_extremum<true>(c.layout, c.extrema, tail, x[0]));
        if (x[2] >= 0) mn = std::min(mn, query_extremum<false>(c.layout, c.extrema, tail, x[0]));
      }
      const double start = x[3] != 0 ? stored_value(c.layout, c.extrema, c.f, x[0]) : 0.0;
      if (x[1] >= 0) o[x[1]] = static_cast<float>(x[3] != 0 ? mx - start : mx);
      if (x[2] >= 0) o[x[2]] = static_cast<float>(x[3] != 0 ? mn - start : mn);
    }
  }

  // Range-dependent features: a point's squared moments and scans are computed once.
  const std::vector<CatalogEntry>& catalog = feature_catalog();
  for (const std::int32_t *g = plan.points_.data(), *end = g + plan.points_.size(); g < end;) {
    const int p = g[0];
    const int count = g[1];
    const int mask = g[2];
    g += 3;
    bool have_squared = false, have_scan = false;
    SquaredMoments m[kWeightingCount];
    double displacement_max = 0.0, deviation_max = 0.0;
    for (int e = 0; e < count; ++e, g += 2) {
      const CatalogEntry& entry = catalog[static_cast<std::size_t>(g[0])];
      const int w = static_cast<int>(entry.spec.weighting);
      double value;
      switch (entry.kind) {
        case FeatureKind::kDisplacementSquared:
        case FeatureKind::kDeviationSquared:
          if (!have_squared) squared_moments(c, p, m, mask), have_squared = true;
          value = squared_value(entry.kind == FeatureKind::kDisplacementSquared
                                    ? m[w].displacement2
                                    : m[w].deviation2,
                                m[w].weight_total, entry.spec.reduction);
          break;
        case FeatureKind::kDisplacementMax:
        case FeatureKind::kDeviationMax:
          if (!have_scan) scan_maxima(c, p, displacement_max, deviation_max), have_scan = true;
          value = entry.kind == FeatureKind::kDisplacementMax ? displacement_max : deviation_max;
          break;
        default:
          value = feature_value(entry, c);
          break;
      }
      o[g[1]] = static_cast<float>(value);
    }
  }
  for (std::size_t k = 0; k < plan.copies_.size(); k += 2) o[plan.copies_[k + 1]] = o[plan.copies_[k]];
  return Status::kOk;
}

}  // namespace labanseg
