// A synthetic Effort training set with known answers: feature k (k = 0..3) carries factor k's
// label ((label - 1) * separation + noise), feature 4 + k a weaker copy, every other feature is
// noise; each group (action) adds its own offset to every feature, which per-group
// standardisation removes. Shifts perturb the features slightly and deterministically.
#pragma once

#include <random>

#include "labanseg/authoring/effort/effort_dataset.h"
#include "labanseg/authoring/effort/effort_training.h"

namespace labanseg::test {

inline EffortTrainingSet synthetic_effort_set(int clips_per_group = 30, int groups = 3,
                                              int features = 40, double separation = 1.5,
                                              std::uint64_t seed = 5) {
  EffortTrainingSet set;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = clips_per_group * groups;
  Eigen::MatrixXd base(n, features);
  for (int g = 0; g < groups; ++g) set.group_names.push_back("action" + std::to_string(g));
  for (int c = 0; c < n; ++c) {
    const int g = c / clips_per_group;
    EffortLabels labels;
    // Independent, roughly balanced labels per factor.
    for (int f = 0; f < kEffortFactorCount; ++f)
      labels[static_cast<std::size_t>(f)] = static_cast<int>(rng() % 3);
    set.labels.push_back(labels);
    set.group.push_back(g);
    set.clip_names.push_back("clip" + std::to_string(c));
    for (int k = 0; k < features; ++k) {
      double v = noise(rng);
      if (k < kEffortFactorCount)
        v = (labels[static_cast<std::size_t>(k)] - 1) * separation + 0.5 * v;
      if (k >= kEffortFactorCount && k < 2 * kEffortFactorCount) {
        v = (labels[static_cast<std::size_t>(k - kEffortFactorCount)] - 1) * 0.5 * separation + v;
      }
      base(c, k) = v + 3.0 * g;  // the group offset
    }
  }
  set.feature_count = features;
  set.max_shift = 2;
  for (int k = 0; k < features; ++k) set.feature_names.push_back("feature" + std::to_string(k));
  set.features = [base](int i, int j, const std::vector<int>& columns) {
    Eigen::MatrixXd out(base.rows(),
                        columns.empty() ? base.cols() : static_cast<Eigen::Index>(columns.size()));
    for (Eigen::Index c = 0; c < out.cols(); ++c) {
      const Eigen::Index src = columns.empty() ? c : columns[static_cast<std::size_t>(c)];
      for (Eigen::Index r = 0; r < out.rows(); ++r) {
        out(r, c) = base(r, src) + 0.05 * (i - j) * std::sin(static_cast<double>(r * 13 + src * 7));
      }
    }
    return out;
  };
  set.unshifted = set.features(0, 0, {});
  return set;
}

// Fast training options for tests: few restarts, a small saliency and K grid, s = 1.
inline EffortTrainOptions fast_effort_options() {
  EffortTrainOptions o;
  o.max_shift = 1;
  o.restarts = 2;
  o.threads = 2;
  o.saliency.rounds = 2;
  o.saliency.subset_size = 10;
  o.saliency.hidden = 4;
  o.saliency.mlp.max_epochs = 80;
  o.k_grid = {2, 4, 8, 16};
  o.k_curve_restarts = 1;
  o.park_probe_hidden = 6;
  o.park_probe_restarts = 1;
  return o;
}

}  // namespace labanseg::test
