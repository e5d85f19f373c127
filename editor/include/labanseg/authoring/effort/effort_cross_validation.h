// Cross-validated accuracy of the unshifted Effort classifier (paper Table 2; DESIGN.md
// method step 6): leave-one-out, and the stricter leave-one-action-out (train on the other
// actions, test on the held-out one).
//
// Protocols (what is relearned inside a fold):
// - leave-one-out: standardisation statistics and the feature selection (saliency ranking, K,
//   PCA, hidden size) are learned once on every clip, as the paper's protocol reads; the nets
//   (validation set, restarts, early stopping) are retrained without the held-out clip. The
//   selection therefore saw the held-out clip's label: an optimistic figure.
// - leave-one-action-out: everything — training-set statistics, saliency, K, PCA, hidden size,
//   validation set, nets — is learned on the other actions only. With per-action
//   standardisation the held-out action is standardised over its own clips (features only),
//   as takes are at test time.
// A clip counts as correct by the paper's rule (the correct output exceeds the sum of the
// other two); confusion matrices count the largest output.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "labanseg/authoring/effort/effort_training.h"

namespace labanseg {

struct EffortCvResult {
  std::string protocol;  // "leave-one-out" or "leave-one-action-out"
  int clips = 0;
  int correct[kEffortFactorCount] = {};
  // confusion[f][true element][largest output]
  int confusion[kEffortFactorCount][kEffortElementCount][kEffortElementCount] = {};
  // Count of the most common true element per factor (the majority-class rate's numerator).
  int majority[kEffortFactorCount] = {};
  // Per held-out action (leave-one-action-out) or per action of the clips (leave-one-out).
  std::vector<std::string> group_names;
  std::vector<std::array<int, kEffortFactorCount>> group_correct;
  std::vector<int> group_clips;
  // The selection of every fold (one for leave-one-out).
  std::vector<EffortSelection> selections;
  // outputs[clip][3 * f + e] of the net that did not see the clip.
  std::vector<std::array<double, kEffortOutputCount>> outputs;
  double seconds = 0.0;

  double accuracy(int factor) const;
  double mean_accuracy() const;
  double majority_rate(int factor) const;
};

// `selection`: reuse a selection learned earlier on every clip (its PCA and hidden size are
// refitted for `options`); nullptr learns it here.
EffortCvResult effort_leave_one_out(const EffortTrainingSet& set, const EffortTrainOptions& options,
                                    const EffortSelection* selection = nullptr,
                                    const EffortProgress& progress = {});

// `fold_selections`: reuse one selection per held-out action (in group order), PCA and hidden
// size refitted for `options`; nullptr learns them here.
EffortCvResult effort_leave_one_action_out(
    const EffortTrainingSet& set, const EffortTrainOptions& options,
    const std::vector<EffortSelection>* fold_selections = nullptr,
    const EffortProgress& progress = {});

}  // namespace labanseg
