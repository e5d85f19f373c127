// Feature saliency after Ruck, Rogers and Kabrisky (1990), averaged over random feature
// subsets (paper 4.1; DESIGN.md method step 5).
//
// The saliency of input i of a trained net is the mean over the training samples x of
// sum_k |d y_k / d x_i| (Ruck et al.'s derivative saliency evaluated at the training vectors).
// There are too many features for one net, so features are dealt into random subsets: each
// round shuffles every feature and cuts the shuffle into subsets of `subset_size`, so every
// feature is drawn exactly once per round. A net is trained on each subset; its saliencies
// are divided by their mean over the subset (so nets of different gain compare), and a
// feature's saliency is the mean over the rounds.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "labanseg/authoring/effort/effort_mlp.h"

namespace labanseg {

// Per-input derivative saliency of `net` over the samples `x` (samples x inputs).
Eigen::VectorXd net_saliency(const MlpNet& net, const Eigen::MatrixXd& x);

struct SaliencyOptions {
  int rounds = 8;         // every feature appears in `rounds` subsets
  int subset_size = 150;  // features per subset (the last subset of a round may be smaller)
  int hidden = 6;         // hidden units of the subset nets
  MlpOptions mlp{150, 0, 0.02, 1e-3, 1.0};  // fixed-length training (no early stopping)
};

// Saliency of every column of `x` (samples x features, standardised) for predicting
// `labels` (class indices in [0, classes)). Deterministic for `seed`, whatever `threads`.
std::vector<double> subset_saliency(const Eigen::MatrixXd& x, const std::vector<int>& labels,
                                    int classes, const SaliencyOptions& options, std::uint64_t seed,
                                    int threads = 1);

// Column indices sorted by decreasing saliency (ties: lower index first).
std::vector<int> rank_by_saliency(const std::vector<double>& saliency);

}  // namespace labanseg
