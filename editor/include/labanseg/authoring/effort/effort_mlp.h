// The Effort nets' learning side (paper 4.1; DESIGN.md method step 6): a two-layer
// feed-forward net of sigmoid units (inputs -> H sigmoid hidden -> O sigmoid outputs),
// targets 0/1, trained by backpropagation with early stopping on a validation set and random
// restarts keeping the net with the lowest validation error.
//
// Our choices where the paper is silent: the loss is the sum over outputs of the binary cross
// entropy (mean over samples), plus an L2 penalty on the weights (not the biases); full-batch
// gradients with Adam steps; weights start uniform in +-init_scale / sqrt(fan_in). Early
// stopping keeps the epoch with the lowest validation loss and stops after `patience` epochs
// without improvement. The "validation error" that ranks restarts is the number of validation
// samples not classified correctly (correct output > sum of the others), ties broken by the
// validation loss. Everything is deterministic for a given seed (our own uniform draws from
// std::mt19937_64, so the numbers do not depend on the standard library's distributions).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace labanseg {

struct MlpNet {
  Eigen::MatrixXd w1;  // hidden x inputs
  Eigen::VectorXd b1;  // hidden
  Eigen::MatrixXd w2;  // outputs x hidden
  Eigen::VectorXd b2;  // outputs

  int inputs() const { return static_cast<int>(w1.cols()); }
  int hidden() const { return static_cast<int>(w1.rows()); }
  int outputs() const { return static_cast<int>(w2.rows()); }
};

// Outputs (samples x outputs, each in (0, 1)) for `x` (samples x inputs); optionally the
// hidden activations (samples x hidden).
Eigen::MatrixXd mlp_forward(const MlpNet& net, const Eigen::MatrixXd& x,
                            Eigen::MatrixXd* hidden = nullptr);

struct MlpOptions {
  int max_epochs = 400;
  int patience = 40;            // epochs without a better validation loss before stopping
  double learning_rate = 0.02;  // Adam step size
  double weight_decay = 1e-3;   // L2 coefficient on the weights
  double init_scale = 1.0;
};

struct MlpFit {
  MlpNet net;
  int epochs = 0;           // epochs run
  int best_epoch = 0;       // epoch whose weights were kept (1-based; 0 = initial weights)
  double train_loss = 0.0;  // at the kept epoch
  double validation_loss = 0.0;
  int validation_errors = 0;  // validation samples not classified correctly
};

// A labelled data set: rows of `x` are samples; labels are class indices in [0, outputs).
struct MlpData {
  const Eigen::MatrixXd* x = nullptr;
  const std::vector<int>* labels = nullptr;
  int size() const { return x ? static_cast<int>(x->rows()) : 0; }
};

// One training run from random weights drawn with `seed`. Without a validation set
// (validation.x == nullptr or empty) it runs max_epochs and keeps the last weights.
MlpFit train_mlp(const MlpData& train, const MlpData& validation, int hidden, int outputs,
                 const MlpOptions& options, std::uint64_t seed);

// `restarts` runs, run r seeded with mix_seed(seed, r); keeps the lowest validation error
// (errors, then loss, then the earlier run). `threads` > 1 runs restarts in parallel with the
// same result.
MlpFit train_mlp_restarts(const MlpData& train, const MlpData& validation, int hidden, int outputs,
                          const MlpOptions& options, int restarts, std::uint64_t seed,
                          int threads = 1);

// The paper's rule: correct when the output of `label` exceeds the sum of the other outputs.
bool effort_output_correct(const double* outputs, int count, int label);
// Index of the largest output (the first on ties).
int effort_winner(const double* outputs, int count);
// Number of rows of `outputs` (samples x classes) not correct for `labels`.
int effort_errors(const Eigen::MatrixXd& outputs, const std::vector<int>& labels);

// Mixes a seed with up to four job coordinates (splitmix64), so that every job of a training
// run (factor, shift, restart, ...) has its own reproducible stream.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                       std::uint64_t c = 0, std::uint64_t d = 0);

}  // namespace labanseg
