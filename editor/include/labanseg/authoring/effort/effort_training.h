// Training the Effort classifier (paper 4.1-4.2; DESIGN.md method steps 5, 6 and 8):
// standardisation, feature selection (saliency ranking, accuracy-vs-K apex), optional PCA,
// the hidden size (Park et al.), and one net per factor for every boundary shift.
//
// Selection, standardisation and PCA are learned once on unshifted data and shared by every
// shift classifier; only the net weights differ per shift. Every random choice is drawn from
// a seed mixed with the job's coordinates (factor, shift, restart, fold, ...), so the result
// is the same for a given seed whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "labanseg/authoring/effort/effort_dataset.h"
#include "labanseg/authoring/effort/effort_mlp.h"
#include "labanseg/authoring/effort/effort_pca.h"
#include "labanseg/authoring/effort/effort_saliency.h"

namespace labanseg {

struct EffortTrainOptions {
  int max_shift = 5;  // shift classifiers for (i, j) in [-s, s]^2
  int restarts = 20;  // random restarts per net, the lowest validation error kept
  std::uint64_t seed = 1;
  int threads = 2;
  // Standardise within each action (train) / over the takes classified (test); else with the
  // training set's statistics.
  bool per_group_standardization = true;
  bool pca = false;  // the paper's PCA of the selected inputs
  double pca_variance = 0.95;
  double park_variance = 0.98;
  int park_probe_hidden = 12;  // hidden units of the net whose weights Park's rule reads
  int park_probe_restarts = 3;
  int min_hidden = 2;
  int fixed_hidden = 0;  // > 0: skip Park's rule and use this hidden size
  SaliencyOptions saliency;
  // Candidate K for the accuracy-vs-K curve (ascending); values beyond the feature count
  // are dropped.
  std::vector<int> k_grid = {2,  4,  6,  8,  10, 12,  15,  20,  25,  30,  35, 40,
                             50, 60, 70, 80, 90, 100, 120, 140, 160, 180, 200};
  int fixed_k = 0;  // > 0: skip the curve and keep this many features
  int k_curve_hidden = 5;
  int k_curve_restarts = 2;
  int k_curve_smoothing = 1;  // the apex is taken on a moving mean over 2w+1 grid points
  MlpOptions mlp;
};

// How features are standardised: per group (action) or with one set of statistics.
struct EffortScaling {
  bool per_group = true;
  Eigen::MatrixXd group_mean, group_std;  // groups x features (per_group)
  Eigen::RowVectorXd mean, std;           // features: the training rows' statistics

  // Standardised copy of `raw` (rows = clips of `set`, in order; columns = `columns` of the
  // bank, or every feature when empty).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& raw, const std::vector<int>& group,
                        const std::vector<int>& columns) const;
};

// Statistics for `scaling`: the training rows' mean/std; per group, each group's statistics
// over all of its clips (features only, no labels: the same as standardising the takes being
// classified at test time).
EffortScaling fit_effort_scaling(const Eigen::MatrixXd& unshifted, const std::vector<int>& group,
                                 const std::vector<int>& train_rows, bool per_group);

struct EffortFactorSelection {
  std::vector<double> saliency;    // per bank feature (0 for features never drawn)
  std::vector<int> ranked;         // bank features by decreasing saliency
  std::vector<int> k_grid;         // the curve (empty when fixed_k was used)
  std::vector<double> k_accuracy;  // inner cross-validated accuracy at each K
  int k = 0;
  std::vector<int> features;  // the K most salient bank features (rank order)
  bool pca = false;
  Pca pca_model;  // over the K standardised features (when pca)
  int hidden = 0;
  int park_probe_hidden = 0;  // 0 when fixed_hidden was used

  int net_inputs() const { return pca ? pca_model.kept() : k; }
};

struct EffortSelection {
  EffortFactorSelection factor[kEffortFactorCount];
  std::vector<int> union_features;  // ascending bank indices of every factor's features
};

// Progress lines ("selection: space saliency 40/120 nets"); may be empty.
using EffortProgress = std::function<void(const std::string& line)>;

// Labels of one factor for the given rows.
std::vector<int> factor_labels(const EffortTrainingSet& set, const std::vector<int>& rows,
                               EffortFactor factor);

// Twelve validation clips: for each factor an indulging, a neutral and a condensing clip,
// drawn at random (seeded) from `rows`, each clip used once. Fewer when `rows` lacks a
// combination.
std::vector<int> choose_validation_rows(const EffortTrainingSet& set, const std::vector<int>& rows,
                                        std::uint64_t seed);

// Net inputs for factor `f` from standardised features `standardised` whose columns are
// `columns` (bank indices): the selection's K features, PCA-projected when enabled.
Eigen::MatrixXd factor_inputs(const EffortFactorSelection& selection,
                              const Eigen::MatrixXd& standardised, const std::vector<int>& columns);

// Saliency, K, PCA and hidden size per factor, learned on `train_rows` of the unshifted
// standardised features `x` (clips x bank features).
EffortSelection select_effort_features(const EffortTrainingSet& set, const Eigen::MatrixXd& x,
                                       const std::vector<int>& train_rows,
                                       const EffortTrainOptions& options,
                                       const EffortProgress& progress = {});

// Applies new PCA/hidden settings to a selection learned earlier (ablations reuse one
// saliency ranking and K): refits PCA when `pca` and recomputes the hidden size.
void refit_effort_pca_hidden(const EffortTrainingSet& set, const Eigen::MatrixXd& x,
                             const std::vector<int>& train_rows, const EffortTrainOptions& options,
                             EffortSelection& selection);

// The nets of one factor for one shift, trained on `train_rows` minus `validation_rows`.
MlpFit train_effort_net(const EffortFactorSelection& selection, const Eigen::MatrixXd& standardised,
                        const std::vector<int>& columns, const EffortTrainingSet& set,
                        EffortFactor factor, const std::vector<int>& train_rows,
                        const std::vector<int>& validation_rows, const EffortTrainOptions& options,
                        std::uint64_t seed);

struct EffortTrainedModel {
  EffortTrainOptions options;
  EffortSelection selection;
  EffortScaling scaling;
  std::vector<int> validation_rows;
  // nets[f][k]: factor f, shift index k (effort_shift_index).
  std::vector<MlpFit> nets[kEffortFactorCount];
  double selection_seconds = 0.0;
  double nets_seconds = 0.0;
};

// The whole training run on every clip of `set`.
EffortTrainedModel train_effort_model(const EffortTrainingSet& set,
                                      const EffortTrainOptions& options,
                                      const EffortProgress& progress = {});

// Rows 0 .. n-1 except those in `excluded`.
std::vector<int> rows_except(int n, const std::vector<int>& excluded);

}  // namespace labanseg
