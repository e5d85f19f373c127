// pca: PCA projection-error segmentation (Barbic et al. 2004, "PCA-SVD"), in-line, per limb
// on the limb's body-frame joint positions, limbs merged, 300-frame cap (paper 5.1).
// Definition and parameters: docs/baselines.md.
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "baseline_methods.h"
#include "per_limb_method.h"

namespace labanseg {

namespace {

constexpr int kDims = 9;  // proximal, middle, distal joint x, y, z
using Vec = Eigen::Matrix<double, kDims, 1>;
using Mat = Eigen::Matrix<double, kDims, kDims>;

// Prefix sums of x and x x^T, so that any window's scatter matrix costs O(D^2).
struct Moments {
  std::vector<Vec> sum;   // sum[f] = sum of x over frames [0, f)
  std::vector<Mat> sum2;  // sum2[f] = sum of x x^T over frames [0, f)

  explicit Moments(const std::vector<LimbFrame>& frames) {
    const std::size_t n = frames.size();
    sum.assign(n + 1, Vec::Zero());
    sum2.assign(n + 1, Mat::Zero());
    for (std::size_t f = 0; f < n; ++f) {
      const LimbFrame& lf = frames[f];
      Vec x;
      x << lf.proximal.x, lf.proximal.y, lf.proximal.z, lf.middle.x, lf.middle.y, lf.middle.z,
          lf.distal.x, lf.distal.y, lf.distal.z;
      sum[f + 1] = sum[f] + x;
      sum2[f + 1] = sum2[f] + x * x.transpose();
    }
  }
  // Eigenvalues (ascending, clamped at 0) of the scatter matrix of frames [a, b] inclusive:
  // sum over the window of (x - mean)(x - mean)^T.
  Vec scatter_eigenvalues(int a, int b) const {
    const double n = static_cast<double>(b - a + 1);
    const Vec s = sum[static_cast<std::size_t>(b + 1)] - sum[static_cast<std::size_t>(a)];
    const Mat q = sum2[static_cast<std::size_t>(b + 1)] - sum2[static_cast<std::size_t>(a)];
    const Mat scatter = q - s * s.transpose() / n;
    Eigen::SelfAdjointEigenSolver<Mat> solver(scatter, Eigen::EigenvaluesOnly);
    return solver.eigenvalues().cwiseMax(0.0);
  }
};

// Smallest r (1 .. D-1) whose largest r eigenvalues keep `tau` of the variance.
int reduced_dimension(const Vec& ascending, double tau) {
  const double total = ascending.sum();
  if (!(total > 0.0)) return 1;
  double kept = 0.0;
  for (int r = 1; r < kDims; ++r) {
    kept += ascending[kDims - r];
    if (kept >= tau * total) return r;
  }
  return kDims - 1;
}

// Projection error of keeping r dimensions: the sum of the D - r smallest eigenvalues.
double projection_error(const Vec& ascending, int r) {
  double e = 0.0;
  for (int k = 0; k < kDims - r; ++k) e += ascending[k];
  return e;
}

class PcaMethod final : public PerLimbMethod {
 public:
  std::string name() const override { return "pca"; }
  std::string description() const override {
    return "PCA segmentation: in-line, cut where the projection error of the growing window onto "
           "the first frames' principal subspace rises abnormally fast (Barbic et al. 2004)";
  }

 protected:
  double merge_threshold_default() const override { return 0.4; }
  // Defaults: the method tuned on all four tuned sources of docs/benchmark.md (its "all" fold).
  std::vector<ParamSpec> limb_params() const override {
    return {
        {"k_sigma", 3.75, 0.25, 10.0, 0.5, "standard deviations",
         "cut when the error derivative exceeds the mean of the earlier ones by this many "
         "deviations"},
        {"tau", 0.89, 0.5, 0.995, 0.02, "fraction",
         "the subspace keeps this share of the variance of the segment's first frames"},
        {"init_s", 2.5, 0.2, 5.0, 0.25, "s",
         "frames that fix the subspace dimension (Barbic: 240 at 120 Hz)"},
        {"lag_s", 0.6, 0.1, 2.0, 0.1, "s",
         "error derivative lag: d_i = e_i - e_(i-lag) (Barbic: 60 at 120 Hz)"},
        max_length_cap(
            "no cut within this of the start: the start moves one frame on (300 frames at 30 Hz)"),
    };
  }

  std::vector<Segment> segment_limb(const LimbInput& limb,
                                    const MethodParams& params) const override {
    const int n = static_cast<int>(limb.frames.size());
    const Moments moments(limb.frames);
    const double k_sigma = param(params, "k_sigma");
    const double tau = param(params, "tau");
    const int init = std::max(3, static_cast<int>(std::lround(param(params, "init_s") * limb.fps)));
    const int lag = std::max(1, static_cast<int>(std::lround(param(params, "lag_s") * limb.fps)));
    const int cap =
        std::max(init + 2 * lag + 1,
                 static_cast<int>(std::lround(param(params, "max_length_s") * limb.fps)));

    std::vector<Segment> out;
    std::vector<double> error;  // error[i - start] for the current start
    int start = 0;
    while (start + init <= n) {
      const int last = std::min(n - 1, start + cap - 1);
      const int r = reduced_dimension(moments.scatter_eigenvalues(start, start + init - 1), tau);
      error.assign(static_cast<std::size_t>(last - start + 1), 0.0);
      // Running mean and variance of the derivatives seen so far (Welford).
      double count = 0.0, mean = 0.0, m2 = 0.0;
      int cut = -1;
      for (int i = start + init - 1; i <= last && cut < 0; ++i) {
        error[static_cast<std::size_t>(i - start)] =
            projection_error(moments.scatter_eigenvalues(start, i), r);
        if (i - lag < start + init - 1) continue;
        const double d = error[static_cast<std::size_t>(i - start)] -
                         error[static_cast<std::size_t>(i - lag - start)];
        if (count >= lag) {
          const double sd = count > 1.0 ? std::sqrt(m2 / (count - 1.0)) : 0.0;
          const double floor = 1e-9 * (1.0 + std::fabs(mean));  // rounding noise is no rise
          if (d > mean + k_sigma * sd + floor) {
            cut = i;
            break;
          }
        }
        count += 1.0;
        const double delta = d - mean;
        mean += delta / count;
        m2 += delta * (d - mean);
      }
      if (cut >= 0) {
        out.push_back(make_segment(start, cut));
        start = cut;  // in-line: restart at the cut
      } else if (last == n - 1) {
        // The take ends within the cap without a cut: the rest is the last segment.
        out.push_back(make_segment(start, n - 1));
        break;
      } else {
        ++start;  // paper 5.1: no cut within the cap, restart one frame later
      }
    }
    return out;
  }

 private:
  static Segment make_segment(int a, int b) {
    Segment s;
    s.start_frame30 = a;
    s.end_frame30 = b;
    s.confidence = 0.5;  // PCA gives no confidence
    return s;
  }
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_pca_method() {
  return std::make_unique<PcaMethod>();
}

}  // namespace labanseg
