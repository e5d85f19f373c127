#include "labanseg/authoring/effort/effort_pca.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace labanseg {
namespace {

// Eigen-decomposition of a symmetric matrix, eigenvalues decreasing, vectors sign-normalised.
void sorted_eigen(const Eigen::MatrixXd& cov, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(cov);
  if (solver.info() != Eigen::Success) throw std::runtime_error("PCA: eigen-decomposition failed");
  const Eigen::Index n = cov.rows();
  values.resize(n);
  vectors.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {  // the solver sorts increasingly
    values(i) = std::max(0.0, solver.eigenvalues()(n - 1 - i));
    Eigen::VectorXd v = solver.eigenvectors().col(n - 1 - i);
    Eigen::Index arg = 0;
    v.cwiseAbs().maxCoeff(&arg);
    if (v(arg) < 0) v = -v;
    vectors.col(i) = v;
  }
}

}  // namespace

Eigen::MatrixXd Pca::project(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd a;
  Eigen::VectorXd c;
  affine(a, c);
  Eigen::MatrixXd z = x * a;
  z.rowwise() += c.transpose();
  return z;
}

void Pca::affine(Eigen::MatrixXd& a, Eigen::VectorXd& c) const {
  a = components;
  if (whiten) {
    for (Eigen::Index k = 0; k < a.cols(); ++k) a.col(k) /= std::sqrt(variances(k));
  }
  c = -(mean.transpose() * a).transpose();
}

int components_for_variance(const Eigen::VectorXd& eigenvalues, double fraction) {
  const double total = eigenvalues.sum();
  if (!(total > 0.0)) return 1;
  double sum = 0.0;
  for (Eigen::Index k = 0; k < eigenvalues.size(); ++k) {
    sum += eigenvalues(k);
    if (sum >= fraction * total - 1e-12 * total) return static_cast<int>(k + 1);
  }
  return static_cast<int>(eigenvalues.size());
}

Pca fit_pca(const Eigen::MatrixXd& x, double fraction, bool whiten) {
  if (x.rows() < 2 || x.cols() < 1)
    throw std::invalid_argument("PCA: need >= 2 samples and >= 1 input");
  Pca pca;
  pca.whiten = whiten;
  pca.mean = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - pca.mean.transpose();
  const Eigen::MatrixXd cov = centred.transpose() * centred / static_cast<double>(x.rows() - 1);
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  sorted_eigen(cov, values, vectors);
  int k = components_for_variance(values, fraction);
  const double total = values.sum();
  while (k > 1 && values(k - 1) <= 1e-12 * total) --k;
  pca.all_variances = values;
  pca.components = vectors.leftCols(k);
  pca.variances = values.head(k);
  if (!(pca.variances(0) > 0.0)) pca.variances.setOnes();  // constant inputs: identity scale
  return pca;
}

int park_hidden_count(const MlpNet& net, double fraction) {
  if (net.hidden() < 2) return net.hidden();
  // Observations: the columns of W1 (one per input), each a hidden-sized vector.
  const Eigen::MatrixXd obs = net.w1.transpose();  // inputs x hidden
  const Eigen::MatrixXd centred = obs.rowwise() - obs.colwise().mean();
  const double dof = obs.rows() > 1 ? static_cast<double>(obs.rows() - 1) : 1.0;
  const Eigen::MatrixXd cov = centred.transpose() * centred / dof;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  sorted_eigen(cov, values, vectors);
  return components_for_variance(values, fraction);
}

}  // namespace labanseg
