// The Effort nets' learning side: backpropagation on separable toy problems, determinism,
// the paper's correctness rule, and the seed mixer.
#include "labanseg/authoring/effort/effort_mlp.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace labanseg;

namespace {

// Three Gaussian blobs in 2-D, one per class, well separated; `n` samples per class.
void blobs(int n, std::uint64_t seed, Eigen::MatrixXd& x, std::vector<int>& y) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  const double centres[3][2] = {{-2.0, 0.0}, {0.0, 2.0}, {2.0, 0.0}};
  x.resize(3 * n, 2);
  y.clear();
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < n; ++i) {
      x(c * n + i, 0) = centres[c][0] + noise(rng);
      x(c * n + i, 1) = centres[c][1] + noise(rng);
      y.push_back(c);
    }
  }
}

}  // namespace

TEST_CASE("a sigmoid net trained by backpropagation learns a separable 3-class problem") {
  Eigen::MatrixXd x, xv, xt;
  std::vector<int> y, yv, yt;
  blobs(30, 1, x, y);
  blobs(4, 2, xv, yv);
  blobs(50, 3, xt, yt);
  const MlpFit fit = train_mlp({&x, &y}, {&xv, &yv}, 4, 3, MlpOptions{}, 11);
  CHECK(fit.validation_errors == 0);
  CHECK(fit.best_epoch > 0);
  CHECK(fit.train_loss < 0.5);
  const Eigen::MatrixXd out = mlp_forward(fit.net, xt);
  REQUIRE(out.rows() == 150);
  CHECK(effort_errors(out, yt) <= 2);  // the paper's strict rule on unseen samples
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    CHECK(out.data()[i] > 0.0);
    CHECK(out.data()[i] < 1.0);
  }
}

TEST_CASE("a net learns XOR-like data that needs its hidden layer") {
  // Class 0 when x0 * x1 > 0, class 2 otherwise; class 1 never appears.
  Eigen::MatrixXd x(200, 2);
  std::vector<int> y;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    double a = u(rng), b = u(rng);
    if (std::abs(a) < 0.1) a += a < 0 ? -0.1 : 0.1;
    if (std::abs(b) < 0.1) b += b < 0 ? -0.1 : 0.1;
    x(i, 0) = a;
    x(i, 1) = b;
    y.push_back(a * b > 0 ? 0 : 2);
  }
  MlpOptions o;
  o.max_epochs = 1500;
  o.learning_rate = 0.05;
  o.weight_decay = 0.0;
  const MlpFit fit = train_mlp_restarts({&x, &y}, {}, 6, 3, o, 3, 21);
  CHECK(effort_errors(mlp_forward(fit.net, x), y) <= 10);
}

TEST_CASE("training is deterministic for a seed, whatever the thread count") {
  Eigen::MatrixXd x, xv;
  std::vector<int> y, yv;
  blobs(20, 5, x, y);
  blobs(4, 6, xv, yv);
  const MlpFit a = train_mlp_restarts({&x, &y}, {&xv, &yv}, 3, 3, MlpOptions{}, 4, 99, 1);
  const MlpFit b = train_mlp_restarts({&x, &y}, {&xv, &yv}, 3, 3, MlpOptions{}, 4, 99, 2);
  CHECK(a.net.w1 == b.net.w1);
  CHECK(a.net.w2 == b.net.w2);
  CHECK(a.net.b1 == b.net.b1);
  CHECK(a.validation_loss == b.validation_loss);
  const MlpFit c = train_mlp_restarts({&x, &y}, {&xv, &yv}, 3, 3, MlpOptions{}, 4, 100, 2);
  CHECK_FALSE(a.net.w1 == c.net.w1);
  // The kept restart has the lowest validation error of the runs.
  for (int r = 0; r < 4; ++r) {
    const MlpFit single = train_mlp({&x, &y}, {&xv, &yv}, 3, 3, MlpOptions{},
                                    mix_seed(99, static_cast<std::uint64_t>(r)));
    CHECK(a.validation_errors <= single.validation_errors);
  }
}

TEST_CASE("early stopping keeps the epoch with the lowest validation loss") {
  Eigen::MatrixXd x, xv;
  std::vector<int> y, yv;
  blobs(15, 7, x, y);
  blobs(3, 8, xv, yv);
  // Noisy validation labels make the validation loss turn upwards at some point.
  yv[0] = 2;
  yv[3] = 0;
  MlpOptions o;
  o.patience = 10;
  o.max_epochs = 2000;
  const MlpFit fit = train_mlp({&x, &y}, {&xv, &yv}, 4, 3, o, 3);
  CHECK(fit.epochs < 2000);
  CHECK(fit.epochs == fit.best_epoch + o.patience);
  CHECK(std::isfinite(fit.validation_loss));
}

TEST_CASE("the paper's rule: correct when the correct output exceeds the sum of the others") {
  const double a[] = {0.6, 0.1, 0.1};
  CHECK(effort_output_correct(a, 3, 0));
  CHECK_FALSE(effort_output_correct(a, 3, 1));
  const double b[] = {0.5, 0.3, 0.3};  // the largest, but not above the sum of the others
  CHECK_FALSE(effort_output_correct(b, 3, 0));
  CHECK(effort_winner(b, 3) == 0);
  const double c[] = {0.2, 0.9, 0.9};
  CHECK(effort_winner(c, 3) == 1);  // the first on ties
}

TEST_CASE("mix_seed separates job coordinates") {
  CHECK(mix_seed(1, 0) != mix_seed(1, 1));
  CHECK(mix_seed(1, 2, 3) != mix_seed(1, 3, 2));
  CHECK(mix_seed(1, 2, 3) == mix_seed(1, 2, 3));
  CHECK(mix_seed(2, 0) != mix_seed(1, 0));
}

TEST_CASE("bad training inputs are refused") {
  Eigen::MatrixXd x(3, 2);
  x.setZero();
  std::vector<int> y = {0, 1, 5};
  CHECK_THROWS_AS(train_mlp({&x, &y}, {}, 2, 3, MlpOptions{}, 1), std::invalid_argument);
  std::vector<int> short_y = {0, 1};
  CHECK_THROWS_AS(train_mlp({&x, &short_y}, {}, 2, 3, MlpOptions{}, 1), std::invalid_argument);
  std::vector<int> ok = {0, 1, 2};
  CHECK_THROWS_AS(train_mlp({&x, &ok}, {}, 0, 3, MlpOptions{}, 1), std::invalid_argument);
  CHECK_THROWS_AS(train_mlp_restarts({&x, &ok}, {}, 2, 3, MlpOptions{}, 0, 1),
                  std::invalid_argument);
}
