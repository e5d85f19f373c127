// The Effort classifier report (docs/effort.md and its PNG plots): Table 2 layout of the
// cross-validated accuracy (leave-one-out and leave-one-action-out), confusion matrices with
// the majority-class rate, the ablation of the paper's steps (per-action standardisation,
// PCA), selected K / PCA / hidden sizes beside the paper's, sorted saliency (paper Fig. 2) and
// accuracy vs number of features (Fig. 3). Reproduced by
// `labanseg train --out assets/models/effort.lsm --report docs/effort.md`.
#pragma once

#include <string>

#include "labanseg/authoring/effort/effort_cross_validation.h"
#include "labanseg/authoring/effort/effort_training.h"

namespace labanseg {

struct EffortReportInputs {
  const EffortTrainedModel* trained = nullptr;  // the default model's training run (required)
  double train_seconds = 0.0;                   // wall time of loading + training it
  int report_restarts = 20;                     // restarts of the cross-validation nets
  std::string command;                          // the command line that reproduces the report
};

// Runs the cross-validations (both protocols, each ablation) and writes `markdown_path` plus
// PNGs named after it (effort.md -> effort_saliency.png, effort_accuracy_vs_k.png) in the
// same folder. Throws InputError when a file cannot be written.
void write_effort_report(const EffortTrainingSet& set, const EffortTrainOptions& options,
                         const EffortReportInputs& inputs, const std::string& markdown_path,
                         const EffortProgress& progress = {});

}  // namespace labanseg
