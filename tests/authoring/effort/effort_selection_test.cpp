// Feature selection: Ruck saliency over random subsets ranks informative features above
// noise; PCA keeps the variance it is asked for; Park's rule reads the rank of the hidden
// weights; the accuracy-vs-K curve finds the informative features.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "effort_synthetic.h"
#include "labanseg/authoring/effort/effort_pca.h"
#include "labanseg/authoring/effort/effort_saliency.h"
#include "labanseg/authoring/effort/effort_training.h"

using namespace labanseg;

TEST_CASE("saliency ranks an informative synthetic feature above noise") {
  // 120 samples, 60 features: feature 17 decides the class, the rest is noise.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd x(120, 60);
  std::vector<int> y;
  for (int i = 0; i < 120; ++i) {
    const int label = i % 3;
    y.push_back(label);
    for (int k = 0; k < 60; ++k) x(i, k) = noise(rng);
    x(i, 17) = (label - 1) * 2.0 + 0.3 * noise(rng);
  }
  SaliencyOptions o;
  o.rounds = 3;
  o.subset_size = 15;
  o.hidden = 4;
  o.mlp.max_epochs = 120;
  const std::vector<double> s = subset_saliency(x, y, 3, o, 8, 2);
  REQUIRE(s.size() == 60);
  const std::vector<int> ranked = rank_by_saliency(s);
  CHECK(ranked[0] == 17);
  const double noise_mean = [&] {
    double sum = 0;
    for (int k = 0; k < 60; ++k) sum += k == 17 ? 0 : s[static_cast<std::size_t>(k)];
    return sum / 59;
  }();
  CHECK(s[17] > 2.0 * noise_mean);
  // Same seed, other thread count: the same saliencies.
  CHECK(subset_saliency(x, y, 3, o, 8, 1) == s);
}

TEST_CASE("net saliency is zero for an input the net ignores") {
  MlpNet net;
  net.w1 = Eigen::MatrixXd(2, 3);
  net.w1 << 1.0, 0.0, -2.0, 0.5, 0.0, 1.0;
  net.b1 = Eigen::VectorXd::Zero(2);
  net.w2 = Eigen::MatrixXd::Ones(3, 2);
  net.b2 = Eigen::VectorXd::Zero(3);
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 3);
  const Eigen::VectorXd s = net_saliency(net, x);
  CHECK(s(1) == 0.0);
  CHECK(s(0) > 0.0);
  CHECK(s(2) > 0.0);
}

TEST_CASE("PCA keeps the requested variance and its projection whitens") {
  // Two strong directions in 5-D plus small noise.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd x(400, 5);
  for (int i = 0; i < 400; ++i) {
    const double a = 3.0 * n(rng), b = 2.0 * n(rng);
    x.row(i) << a + b, a - b, 0.5 * a, b, 0.0;
    for (int k = 0; k < 5; ++k) x(i, k) += 0.05 * n(rng) + 7.0;
  }
  const Pca pca = fit_pca(x, 0.95);
  CHECK(pca.kept() == 2);
  CHECK(pca.all_variances.size() == 5);
  const Eigen::MatrixXd z = pca.project(x);
  const Eigen::RowVectorXd mean = z.colwise().mean();
  CHECK(std::abs(mean(0)) < 1e-9);
  const Eigen::MatrixXd cov = (z.rowwise() - mean).transpose() * (z.rowwise() - mean) / 399.0;
  CHECK(cov(0, 0) == doctest::Approx(1.0));
  CHECK(cov(1, 1) == doctest::Approx(1.0));
  CHECK(std::abs(cov(0, 1)) < 1e-9);
  CHECK(fit_pca(x, 0.9999).kept() >= 4);
  CHECK(components_for_variance(Eigen::Vector3d(5, 3, 2), 0.8) == 2);
  CHECK(components_for_variance(Eigen::Vector3d(5, 3, 2), 0.5) == 1);
}

TEST_CASE("Park's rule counts the principal directions of the hidden weights") {
  MlpNet net;
  // 6 hidden units whose weight rows span only 2 directions.
  Eigen::MatrixXd basis = Eigen::MatrixXd::Random(2, 40);
  Eigen::MatrixXd mix(6, 2);
  mix << 1, 0, 0, 1, 1, 1, 2, -1, -1, 3, 0.5, 0.5;
  net.w1 = mix * basis;
  net.b1 = Eigen::VectorXd::Zero(6);
  net.w2 = Eigen::MatrixXd::Ones(3, 6);
  net.b2 = Eigen::VectorXd::Zero(3);
  CHECK(park_hidden_count(net, 0.98) <= 2);
  net.w1 = Eigen::MatrixXd::Random(6, 200);
  CHECK(park_hidden_count(net, 0.98) >= 5);
}

TEST_CASE("feature selection on synthetic data keeps the informative features") {
  const EffortTrainingSet set = test::synthetic_effort_set();
  EffortTrainOptions o = test::fast_effort_options();
  const std::vector<int> all = rows_except(set.clip_count(), {});
  const EffortScaling scaling = fit_effort_scaling(set.unshifted, set.group, all, true);
  const Eigen::MatrixXd xs = scaling.apply(set.unshifted, set.group, {});
  const EffortSelection sel = select_effort_features(set, xs, all, o);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactorSelection& s = sel.factor[f];
    CHECK(s.ranked[0] == f);  // the strong carrier of factor f's label
    CHECK(s.k_grid.size() == 4);
    CHECK(s.k >= 2);
    CHECK(std::find(s.features.begin(), s.features.end(), f) != s.features.end());
    CHECK(s.hidden >= o.min_hidden);
    CHECK(s.hidden <= o.park_probe_hidden);
    CHECK_FALSE(s.pca);
    // The best K classifies well above chance in the inner cross-validation.
    CHECK(*std::max_element(s.k_accuracy.begin(), s.k_accuracy.end()) > 0.8);
  }
  CHECK(std::is_sorted(sel.union_features.begin(), sel.union_features.end()));
}

TEST_CASE("the validation set holds an indulging, neutral and condensing clip per factor") {
  const EffortTrainingSet set = test::synthetic_effort_set();
  const std::vector<int> rows = rows_except(set.clip_count(), {0, 1, 2});
  const std::vector<int> v = choose_validation_rows(set, rows, 42);
  CHECK(v.size() == 12);
  CHECK(std::is_sorted(v.begin(), v.end()));
  CHECK(std::adjacent_find(v.begin(), v.end()) == v.end());
  for (int r : v) CHECK(r > 2);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    int seen[3] = {};
    for (int r : v) ++seen[set.labels[static_cast<std::size_t>(r)][static_cast<std::size_t>(f)]];
    CHECK(seen[0] >= 1);
    CHECK(seen[1] >= 1);
    CHECK(seen[2] >= 1);
  }
  CHECK(choose_validation_rows(set, rows, 42) == v);
}

TEST_CASE("per-group standardisation removes each group's offset") {
  const EffortTrainingSet set = test::synthetic_effort_set();
  const std::vector<int> all = rows_except(set.clip_count(), {});
  const EffortScaling per_group = fit_effort_scaling(set.unshifted, set.group, all, true);
  const Eigen::MatrixXd xs = per_group.apply(set.unshifted, set.group, {});
  for (int g = 0; g < 3; ++g) {
    double sum = 0;
    for (int c = 0; c < set.clip_count(); ++c)
      sum += set.group[static_cast<std::size_t>(c)] == g ? xs(c, 20) : 0.0;
    CHECK(std::abs(sum) < 1e-9);
  }
  const EffortScaling global = fit_effort_scaling(set.unshifted, set.group, all, false);
  const Eigen::MatrixXd xg = global.apply(set.unshifted, set.group, {});
  CHECK(std::abs(xg.col(20).mean()) < 1e-9);
  CHECK(xg(set.clip_count() - 1, 20) > xg(0, 20));  // the group offset is still there
}
