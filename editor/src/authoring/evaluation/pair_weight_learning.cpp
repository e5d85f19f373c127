#include "labanseg/authoring/evaluation/pair_weight_learning.h"

#include <cmath>

#include <Eigen/Dense>

#include "labanseg/authoring/segmentation/lma_segmenter.h"

namespace labanseg {

namespace {

constexpr int kFeatures = kPairTermCount + 1;  // the terms and the bias
constexpr int kNewtonSteps = 25;

struct Sample {
  Eigen::Matrix<double, kFeatures, 1> x;
  double y = 0.0;       // 1 = matches a truth span
  double weight = 0.0;  // per-source, per-class share
};

}  // namespace

LearnedPairWeights learn_pair_weights(const std::vector<LoadedSource>& sources, const MethodParams& params,
                                      const PairTermMask& use, double tolerance_s, const MethodContext& context,
                                      double l2) {
  LearnedPairWeights out;
  std::vector<Sample> samples;
  for (const LoadedSource& source : sources) {
    const std::size_t first = samples.size();
    int positives = 0;
    for (const EvalTake& t : source.takes) {
      SegmentationInput input;
      input.take = &t.take;
      input.tracks = &t.tracks;
      input.effort_model = context.effort_model;
      input.threads = context.threads;
      input.repeated = true;  // the tuner segments these takes next: keep the analyses
      std::vector<TimeSpan> truth;
      for (const TruthSpan& s : t.truth) truth.push_back({s.start_s, s.end_s});
      for (const PairSample& p : lma_pair_samples(input, params)) {
        if (!p.eligible) continue;
        Sample s;
        for (int k = 0; k < kPairTermCount; ++k) {
          s.x[k] = use[static_cast<std::size_t>(k)] ? p.z[static_cast<std::size_t>(k)] : 0.0;  // unused: weight 0
        }
        s.x[kPairTermCount] = 1.0;
        const TimeSpan span{p.start_frame30 / t.tracks.fps, p.end_frame30 / t.tracks.fps};
        s.y = matches_any(truth, span, tolerance_s) ? 1.0 : 0.0;
        positives += s.y > 0.0 ? 1 : 0;
        samples.push_back(s);
      }
    }
    const std::size_t n = samples.size() - first;
    const int negatives = static_cast<int>(n) - positives;
    for (std::size_t i = first; i < samples.size(); ++i) {  // each class of the source: half of 1
      const int in_class = samples[i].y > 0.0 ? positives : negatives;
      samples[i].weight = (positives > 0 && negatives > 0 ? 0.5 : 1.0) / in_class;
    }
    out.positives += positives;
  }
  out.samples = static_cast<int>(samples.size());
  if (out.positives == 0 || out.positives == out.samples) return out;  // one class: nothing to learn

  Eigen::Matrix<double, kFeatures, 1> w = Eigen::Matrix<double, kFeatures, 1>::Zero();
  const double penalty = l2 * static_cast<double>(sources.size());
  for (int step = 0; step < kNewtonSteps; ++step) {
    Eigen::Matrix<double, kFeatures, 1> gradient = Eigen::Matrix<double, kFeatures, 1>::Zero();
    Eigen::Matrix<double, kFeatures, kFeatures> hessian = Eigen::Matrix<double, kFeatures, kFeatures>::Zero();
    for (const Sample& s : samples) {
      const double p = 1.0 / (1.0 + std::exp(-w.dot(s.x)));
      gradient += s.weight * (p - s.y) * s.x;
      hessian += s.weight * p * (1.0 - p) * s.x * s.x.transpose();
    }
    for (int k = 0; k < kPairTermCount; ++k) {  // the bias is not penalised
      gradient[k] += penalty * w[k];
      hessian(k, k) += penalty;
    }
    const Eigen::Matrix<double, kFeatures, 1> delta = hessian.ldlt().solve(gradient);
    w -= delta;
    if (delta.norm() < 1e-9) break;
  }
  for (int k = 0; k < kPairTermCount; ++k) out.weights[static_cast<std::size_t>(k)] = w[k];
  out.bias = w[kPairTermCount];
  return out;
}

}  // namespace labanseg
