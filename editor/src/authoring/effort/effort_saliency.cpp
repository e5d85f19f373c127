#include "labanseg/authoring/effort/effort_saliency.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "labanseg/authoring/effort/effort_parallel.h"

namespace labanseg {

Eigen::VectorXd net_saliency(const MlpNet& net, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd hidden;
  const Eigen::MatrixXd y = mlp_forward(net, x, &hidden);
  const Eigen::MatrixXd dy = y.array() * (1.0 - y.array());            // n x O
  const Eigen::MatrixXd dh = hidden.array() * (1.0 - hidden.array());  // n x H
  Eigen::VectorXd saliency = Eigen::VectorXd::Zero(net.inputs());
  Eigen::MatrixXd g(net.outputs(), net.hidden());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    // d y_k / d x = dy_k * sum_j w2_kj * dh_j * w1_j.
    g = dy.row(i).transpose().asDiagonal() * net.w2 * dh.row(i).transpose().asDiagonal();
    saliency += (g * net.w1).cwiseAbs().colwise().sum().transpose();
  }
  if (x.rows() > 0) saliency /= static_cast<double>(x.rows());
  return saliency;
}

std::vector<double> subset_saliency(const Eigen::MatrixXd& x, const std::vector<int>& labels,
                                    int classes, const SaliencyOptions& options, std::uint64_t seed,
                                    int threads) {
  const int features = static_cast<int>(x.cols());
  if (features < 1 || options.rounds < 1 || options.subset_size < 1) {
    throw std::invalid_argument("subset_saliency: no features, rounds or subset size");
  }
  const int size = std::min(options.subset_size, features);
  const int per_round = (features + size - 1) / size;
  // Deal the subsets up front (serially) so they do not depend on scheduling.
  std::vector<std::vector<int>> subsets;
  for (int r = 0; r < options.rounds; ++r) {
    std::vector<int> order(static_cast<std::size_t>(features));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(mix_seed(seed, 1, static_cast<std::uint64_t>(r)));
    for (int i = features - 1; i > 0; --i) {  // Fisher-Yates with our own draws
      const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    }
    for (int s = 0; s < per_round; ++s) {
      const int first = s * size;
      const int last = std::min(features, first + size);
      subsets.emplace_back(order.begin() + first, order.begin() + last);
    }
  }
  std::vector<Eigen::VectorXd> results(subsets.size());
  const MlpData none;
  run_parallel_jobs(static_cast<int>(subsets.size()), threads, [&](int job) {
    const std::vector<int>& cols = subsets[static_cast<std::size_t>(job)];
    Eigen::MatrixXd xs(x.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c)
      xs.col(static_cast<Eigen::Index>(c)) = x.col(cols[c]);
    const MlpData train{&xs, &labels};
    const MlpFit fit = train_mlp(train, none, options.hidden, classes, options.mlp,
                                 mix_seed(seed, 2, static_cast<std::uint64_t>(job)));
    Eigen::VectorXd s = net_saliency(fit.net, xs);
    const double mean = s.mean();
    if (mean > 0.0) s /= mean;
    results[static_cast<std::size_t>(job)] = std::move(s);
  });
  std::vector<double> saliency(static_cast<std::size_t>(features), 0.0);
  std::vector<int> draws(static_cast<std::size_t>(features), 0);
  for (std::size_t job = 0; job < subsets.size(); ++job) {
    const std::vector<int>& cols = subsets[job];
    for (std::size_t c = 0; c < cols.size(); ++c) {
      saliency[static_cast<std::size_t>(cols[c])] += results[job](static_cast<Eigen::Index>(c));
      ++draws[static_cast<std::size_t>(cols[c])];
    }
  }
  for (int f = 0; f < features; ++f) {
    if (draws[static_cast<std::size_t>(f)] > 0)
      saliency[static_cast<std::size_t>(f)] /= draws[static_cast<std::size_t>(f)];
  }
  return saliency;
}

std::vector<int> rank_by_saliency(const std::vector<double>& saliency) {
  std::vector<int> order(saliency.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return saliency[static_cast<std::size_t>(a)] > saliency[static_cast<std::size_t>(b)];
  });
  return order;
}

}  // namespace labanseg
