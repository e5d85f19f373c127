// PCA of the selected inputs and the Park et al. (1996) hidden-size rule (paper 4.1;
// DESIGN.md method step 5). PCA is linear, so the model builder folds it into the nets'
// first layer (method step 11).
#pragma once

#include <Eigen/Core>

#include "labanseg/authoring/effort/effort_mlp.h"

namespace labanseg {

// z = ((x - mean) * components) / sqrt(variances) when whitened, else without the division.
struct Pca {
  Eigen::VectorXd mean;           // inputs
  Eigen::MatrixXd components;     // inputs x kept, columns by decreasing variance, unit length
  Eigen::VectorXd variances;      // kept eigenvalues (sample covariance, n - 1)
  Eigen::VectorXd all_variances;  // every eigenvalue, decreasing (for reports)
  bool whiten = true;

  int inputs() const { return static_cast<int>(components.rows()); }
  int kept() const { return static_cast<int>(components.cols()); }
  // Projects rows of `x` (samples x inputs) to samples x kept.
  Eigen::MatrixXd project(const Eigen::MatrixXd& x) const;
  // The projection as an affine map z = x * A + c: A (inputs x kept), c (kept).
  void affine(Eigen::MatrixXd& a, Eigen::VectorXd& c) const;
};

// Smallest k whose leading eigenvalues (sorted decreasingly) hold `fraction` of their sum
// (at least 1).
int components_for_variance(const Eigen::VectorXd& eigenvalues, double fraction);

// PCA of the rows of `x` keeping `fraction` of the variance (Eigen SelfAdjointEigenSolver on
// the covariance). Components are sign-normalised (largest |entry| positive) so results are
// reproducible. Components with a variance below 1e-12 of the total are never kept.
Pca fit_pca(const Eigen::MatrixXd& x, double fraction, bool whiten = true);

// Park et al.'s rule as the paper applies it: PCA of the hidden-layer weights of a trained
// net. The hidden weight matrix W1 (hidden x inputs) is read as `inputs` observations of a
// hidden-sized vector; the number of principal directions holding `fraction` of their
// variance is the hidden size worth keeping (1 .. hidden).
int park_hidden_count(const MlpNet& net, double fraction);

}  // namespace labanseg
