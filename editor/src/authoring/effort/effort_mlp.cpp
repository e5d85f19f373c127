#include "labanseg/authoring/effort/effort_mlp.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "labanseg/authoring/effort/effort_parallel.h"

namespace labanseg {
namespace {

// Uniform in [-1, 1) from the top 53 bits of one draw (portable across standard libraries).
double uniform_pm1(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

void sigmoid_inplace(Eigen::MatrixXd& m) {
  m = (1.0 + (-m.array()).exp()).inverse().matrix();
}

// Mean over samples of the summed binary cross entropy of `y` against one-hot `labels`.
double cross_entropy(const Eigen::MatrixXd& y, const std::vector<int>& labels) {
  constexpr double kEps = 1e-12;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    for (Eigen::Index k = 0; k < y.cols(); ++k) {
      const double p = y(i, k);
      sum -= (k == labels[static_cast<std::size_t>(i)]) ? std::log(p + kEps)
                                                        : std::log(1.0 - p + kEps);
    }
  }
  return y.rows() > 0 ? sum / static_cast<double>(y.rows()) : 0.0;
}

struct Adam {
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  void step(Eigen::Ref<Eigen::MatrixXd> w, const Eigen::MatrixXd& g, Eigen::MatrixXd& m,
            Eigen::MatrixXd& v, double lr, int t) const {
    m = beta1 * m + (1.0 - beta1) * g;
    v = beta2 * v + (1.0 - beta2) * g.cwiseProduct(g);
    const double c1 = 1.0 - std::pow(beta1, t), c2 = 1.0 - std::pow(beta2, t);
    w.array() -= lr * (m.array() / c1) / ((v.array() / c2).sqrt() + eps);
  }
};

void check_data(const MlpData& d, int outputs, const char* what) {
  if (d.x == nullptr || d.labels == nullptr) {
    if (d.x != nullptr || d.labels != nullptr) {
      throw std::invalid_argument(std::string(what) + ": samples and labels must both be given");
    }
    return;
  }
  if (static_cast<std::size_t>(d.x->rows()) != d.labels->size()) {
    throw std::invalid_argument(std::string(what) + ": one label per sample expected");
  }
  for (int l : *d.labels) {
    if (l < 0 || l >= outputs)
      throw std::invalid_argument(std::string(what) + ": label out of range");
  }
}

bool better(const MlpFit& a, const MlpFit& b) {
  if (a.validation_errors != b.validation_errors) return a.validation_errors < b.validation_errors;
  return a.validation_loss < b.validation_loss;
}

}  // namespace

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c,
                       std::uint64_t d) {
  auto splitmix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  std::uint64_t h = splitmix(seed);
  for (std::uint64_t v : {a, b, c, d}) h = splitmix(h ^ splitmix(v + 0x632be59bd9b4e019ull));
  return h;
}

Eigen::MatrixXd mlp_forward(const MlpNet& net, const Eigen::MatrixXd& x, Eigen::MatrixXd* hidden) {
  Eigen::MatrixXd a1 = x * net.w1.transpose();
  a1.rowwise() += net.b1.transpose();
  sigmoid_inplace(a1);
  Eigen::MatrixXd y = a1 * net.w2.transpose();
  y.rowwise() += net.b2.transpose();
  sigmoid_inplace(y);
  if (hidden) *hidden = std::move(a1);
  return y;
}

bool effort_output_correct(const double* outputs, int count, int label) {
  double others = 0.0;
  for (int k = 0; k < count; ++k) others += k == label ? 0.0 : outputs[k];
  return outputs[label] > others;
}

int effort_winner(const double* outputs, int count) {
  int best = 0;
  for (int k = 1; k < count; ++k) best = outputs[k] > outputs[best] ? k : best;
  return best;
}

int effort_errors(const Eigen::MatrixXd& outputs, const std::vector<int>& labels) {
  int errors = 0;
  Eigen::RowVectorXd row(outputs.cols());
  for (Eigen::Index i = 0; i < outputs.rows(); ++i) {
    row = outputs.row(i);
    errors += effort_output_correct(row.data(), static_cast<int>(row.size()),
                                    labels[static_cast<std::size_t>(i)])
                  ? 0
                  : 1;
  }
  return errors;
}

MlpFit train_mlp(const MlpData& train, const MlpData& validation, int hidden, int outputs,
                 const MlpOptions& options, std::uint64_t seed) {
  check_data(train, outputs, "training set");
  check_data(validation, outputs, "validation set");
  if (train.size() == 0 || hidden < 1 || outputs < 1) {
    throw std::invalid_argument("train_mlp: empty training set or zero-sized layer");
  }
  const Eigen::MatrixXd& x = *train.x;
  const int n = static_cast<int>(x.rows());
  const int d = static_cast<int>(x.cols());
  const bool has_validation = validation.size() > 0;
  if (has_validation && validation.x->cols() != d) {
    throw std::invalid_argument("train_mlp: validation inputs differ in size");
  }

  std::mt19937_64 rng(seed);
  MlpNet net;
  net.w1.resize(hidden, d);
  net.w2.resize(outputs, hidden);
  const double a1 = options.init_scale / std::sqrt(static_cast<double>(d > 0 ? d : 1));
  const double a2 = options.init_scale / std::sqrt(static_cast<double>(hidden));
  for (Eigen::Index i = 0; i < net.w1.size(); ++i) net.w1.data()[i] = a1 * uniform_pm1(rng);
  for (Eigen::Index i = 0; i < net.w2.size(); ++i) net.w2.data()[i] = a2 * uniform_pm1(rng);
  net.b1 = Eigen::VectorXd::Zero(hidden);
  net.b2 = Eigen::VectorXd::Zero(outputs);

  Eigen::MatrixXd targets = Eigen::MatrixXd::Zero(n, outputs);
  for (int i = 0; i < n; ++i) targets(i, (*train.labels)[static_cast<std::size_t>(i)]) = 1.0;

  Eigen::MatrixXd mw1 = Eigen::MatrixXd::Zero(hidden, d), vw1 = mw1;
  Eigen::MatrixXd mb1 = Eigen::MatrixXd::Zero(hidden, 1), vb1 = mb1;
  Eigen::MatrixXd mw2 = Eigen::MatrixXd::Zero(outputs, hidden), vw2 = mw2;
  Eigen::MatrixXd mb2 = Eigen::MatrixXd::Zero(outputs, 1), vb2 = mb2;
  Eigen::MatrixXd act1(n, hidden), y(n, outputs), dz2(n, outputs), dz1(n, hidden);
  Eigen::MatrixXd gw1(hidden, d), gw2(outputs, hidden), gb1(hidden, 1), gb2(outputs, 1);
  const Adam adam;
  const double inv_n = 1.0 / n;

  MlpFit best;
  best.net = net;
  best.validation_loss = std::numeric_limits<double>::infinity();
  best.validation_errors = validation.size();
  if (has_validation) {
    const Eigen::MatrixXd yv = mlp_forward(net, *validation.x);
    best.validation_loss = cross_entropy(yv, *validation.labels);
    best.validation_errors = effort_errors(yv, *validation.labels);
  }
  int since_best = 0;
  int epoch = 0;
  for (epoch = 1; epoch <= options.max_epochs; ++epoch) {
    act1.noalias() = x * net.w1.transpose();
    act1.rowwise() += net.b1.transpose();
    sigmoid_inplace(act1);
    y.noalias() = act1 * net.w2.transpose();
    y.rowwise() += net.b2.transpose();
    sigmoid_inplace(y);
    // d(loss)/d(pre-activation) of a sigmoid output under cross entropy is (y - t) / n.
    dz2 = (y - targets) * inv_n;
    gw2.noalias() = dz2.transpose() * act1;
    gw2 += options.weight_decay * net.w2;
    gb2 = dz2.colwise().sum().transpose();
    dz1.noalias() = dz2 * net.w2;
    dz1.array() *= act1.array() * (1.0 - act1.array());
    gw1.noalias() = dz1.transpose() * x;
    gw1 += options.weight_decay * net.w1;
    gb1 = dz1.colwise().sum().transpose();
    adam.step(net.w1, gw1, mw1, vw1, options.learning_rate, epoch);
    adam.step(net.b1, gb1, mb1, vb1, options.learning_rate, epoch);
    adam.step(net.w2, gw2, mw2, vw2, options.learning_rate, epoch);
    adam.step(net.b2, gb2, mb2, vb2, options.learning_rate, epoch);

    if (has_validation) {
      const Eigen::MatrixXd yv = mlp_forward(net, *validation.x);
      const double loss = cross_entropy(yv, *validation.labels);
      if (loss < best.validation_loss) {
        best.net = net;
        best.best_epoch = epoch;
        best.validation_loss = loss;
        best.validation_errors = effort_errors(yv, *validation.labels);
        since_best = 0;
      } else if (++since_best >= options.patience) {
        break;
      }
    }
  }
  if (!has_validation) {
    best.net = net;
    best.best_epoch = options.max_epochs;
    best.validation_loss = 0.0;
    best.validation_errors = 0;
  }
  best.epochs = epoch > options.max_epochs ? options.max_epochs : epoch;
  best.train_loss = cross_entropy(mlp_forward(best.net, x), *train.labels);
  return best;
}

MlpFit train_mlp_restarts(const MlpData& train, const MlpData& validation, int hidden, int outputs,
                          const MlpOptions& options, int restarts, std::uint64_t seed,
                          int threads) {
  if (restarts < 1) throw std::invalid_argument("train_mlp_restarts: restarts must be >= 1");
  std::vector<MlpFit> fits(static_cast<std::size_t>(restarts));
  run_parallel_jobs(restarts, threads, [&](int r) {
    fits[static_cast<std::size_t>(r)] = train_mlp(train, validation, hidden, outputs, options,
                                                  mix_seed(seed, static_cast<std::uint64_t>(r)));
  });
  std::size_t best = 0;
  for (std::size_t r = 1; r < fits.size(); ++r) best = better(fits[r], fits[best]) ? r : best;
  return fits[best];
}

}  // namespace labanseg
