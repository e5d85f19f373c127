#include "labanseg/authoring/effort/effort_training.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>

#include "labanseg/authoring/effort/effort_parallel.h"

namespace labanseg {
namespace {

constexpr double kMinStd = 1e-9;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::MatrixXd take_rows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = m.row(rows[r]);
  return out;
}

Eigen::MatrixXd take_cols(const Eigen::MatrixXd& m, const std::vector<int>& cols) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c)
    out.col(static_cast<Eigen::Index>(c)) = m.col(cols[c]);
  return out;
}

// Serialises progress lines from worker threads.
class ProgressSink {
 public:
  explicit ProgressSink(const EffortProgress& progress) : progress_(progress) {}
  void line(const std::string& text) {
    if (!progress_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    progress_(text);
  }
  // Reports "what done/total" about every `every` completions and at the end.
  void tick(const std::string& what, int total, int every) {
    const int done = ++done_;
    if (done == total || (every > 0 && done % every == 0)) {
      line(what + " " + std::to_string(done) + "/" + std::to_string(total));
    }
  }
  void reset() { done_ = 0; }

 private:
  const EffortProgress& progress_;
  std::mutex mutex_;
  std::atomic<int> done_{0};
};

// Inner folds over `rows` for the accuracy-vs-K curve: one per group when there are >= 3
// groups (what generalises across actions), else up to 5 seeded random folds.
std::vector<std::vector<int>> inner_folds(const EffortTrainingSet& set,
                                          const std::vector<int>& rows, std::uint64_t seed) {
  std::map<int, std::vector<int>> by_group;
  for (int r : rows) by_group[set.group[static_cast<std::size_t>(r)]].push_back(r);
  std::vector<std::vector<int>> folds;
  if (by_group.size() >= 3) {
    for (auto& g : by_group) folds.push_back(g.second);
    return folds;
  }
  std::vector<int> order = rows;
  std::mt19937_64 rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) {
    std::swap(order[i - 1], order[static_cast<std::size_t>(rng() % i)]);
  }
  const std::size_t k = std::min<std::size_t>(5, order.size());
  folds.resize(k);
  for (std::size_t i = 0; i < order.size(); ++i) folds[i % k].push_back(order[i]);
  for (auto& f : folds) std::sort(f.begin(), f.end());
  return folds;
}

int count_correct(const Eigen::MatrixXd& outputs, const std::vector<int>& labels) {
  return static_cast<int>(labels.size()) - effort_errors(outputs, labels);
}

}  // namespace

std::vector<int> rows_except(int n, const std::vector<int>& excluded) {
  const std::set<int> skip(excluded.begin(), excluded.end());
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (!skip.count(i)) rows.push_back(i);
  }
  return rows;
}

Eigen::MatrixXd EffortScaling::apply(const Eigen::MatrixXd& raw, const std::vector<int>& group,
                                     const std::vector<int>& columns) const {
  Eigen::MatrixXd out(raw.rows(), raw.cols());
  for (Eigen::Index c = 0; c < raw.cols(); ++c) {
    const Eigen::Index src = columns.empty() ? c : columns[static_cast<std::size_t>(c)];
    for (Eigen::Index r = 0; r < raw.rows(); ++r) {
      double m, s;
      if (per_group) {
        const Eigen::Index g = group[static_cast<std::size_t>(r)];
        m = group_mean(g, src);
        s = group_std(g, src);
      } else {
        m = mean(src);
        s = std(src);
      }
      out(r, c) = s > kMinStd ? (raw(r, c) - m) / s : 0.0;
    }
  }
  return out;
}

EffortScaling fit_effort_scaling(const Eigen::MatrixXd& unshifted, const std::vector<int>& group,
                                 const std::vector<int>& train_rows, bool per_group) {
  if (train_rows.empty()) throw std::invalid_argument("fit_effort_scaling: no training rows");
  EffortScaling s;
  s.per_group = per_group;
  const Eigen::MatrixXd train = take_rows(unshifted, train_rows);
  s.mean = train.colwise().mean();
  s.std = ((train.rowwise() - s.mean).array().square().colwise().mean()).sqrt();
  if (per_group) {
    int groups = 0;
    for (int g : group) groups = std::max(groups, g + 1);
    s.group_mean = Eigen::MatrixXd::Zero(groups, unshifted.cols());
    s.group_std = Eigen::MatrixXd::Zero(groups, unshifted.cols());
    for (int g = 0; g < groups; ++g) {
      std::vector<int> rows;
      for (std::size_t r = 0; r < group.size(); ++r) {
        if (group[r] == g) rows.push_back(static_cast<int>(r));
      }
      if (rows.empty()) continue;
      const Eigen::MatrixXd m = take_rows(unshifted, rows);
      const Eigen::RowVectorXd mean = m.colwise().mean();
      s.group_mean.row(g) = mean;
      s.group_std.row(g) = ((m.rowwise() - mean).array().square().colwise().mean()).sqrt();
    }
  }
  return s;
}

std::vector<int> factor_labels(const EffortTrainingSet& set, const std::vector<int>& rows,
                               EffortFactor factor) {
  std::vector<int> y;
  y.reserve(rows.size());
  for (int r : rows)
    y.push_back(set.labels[static_cast<std::size_t>(r)][static_cast<std::size_t>(factor)]);
  return y;
}

std::vector<int> choose_validation_rows(const EffortTrainingSet& set, const std::vector<int>& rows,
                                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> chosen;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    for (int e = 0; e < kEffortElementCount; ++e) {
      std::vector<int> candidates;
      for (int r : rows) {
        if (set.labels[static_cast<std::size_t>(r)][static_cast<std::size_t>(f)] == e &&
            std::find(chosen.begin(), chosen.end(), r) == chosen.end()) {
          candidates.push_back(r);
        }
      }
      if (candidates.empty()) continue;
      chosen.push_back(candidates[static_cast<std::size_t>(rng() % candidates.size())]);
    }
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

Eigen::MatrixXd factor_inputs(const EffortFactorSelection& selection,
                              const Eigen::MatrixXd& standardised,
                              const std::vector<int>& columns) {
  std::vector<int> cols;
  cols.reserve(selection.features.size());
  for (int feature : selection.features) {
    if (columns.empty()) {
      cols.push_back(feature);
      continue;
    }
    const auto it = std::lower_bound(columns.begin(), columns.end(), feature);
    if (it == columns.end() || *it != feature) {
      throw std::invalid_argument("factor_inputs: a selected feature is not among the columns");
    }
    cols.push_back(static_cast<int>(it - columns.begin()));
  }
  const Eigen::MatrixXd x = take_cols(standardised, cols);
  return selection.pca ? selection.pca_model.project(x) : x;
}

MlpFit train_effort_net(const EffortFactorSelection& selection, const Eigen::MatrixXd& standardised,
                        const std::vector<int>& columns, const EffortTrainingSet& set,
                        EffortFactor factor, const std::vector<int>& train_rows,
                        const std::vector<int>& validation_rows, const EffortTrainOptions& options,
                        std::uint64_t seed) {
  const Eigen::MatrixXd inputs = factor_inputs(selection, standardised, columns);
  std::vector<int> fit_rows;
  for (int r : train_rows) {
    if (!std::binary_search(validation_rows.begin(), validation_rows.end(), r))
      fit_rows.push_back(r);
  }
  const Eigen::MatrixXd xt = take_rows(inputs, fit_rows);
  const Eigen::MatrixXd xv = take_rows(inputs, validation_rows);
  const std::vector<int> yt = factor_labels(set, fit_rows, factor);
  const std::vector<int> yv = factor_labels(set, validation_rows, factor);
  const MlpData train{&xt, &yt};
  const MlpData validation = validation_rows.empty() ? MlpData{} : MlpData{&xv, &yv};
  return train_mlp_restarts(train, validation, selection.hidden, kEffortElementCount, options.mlp,
                            options.restarts, seed, 1);
}

void refit_effort_pca_hidden(const EffortTrainingSet& set, const Eigen::MatrixXd& x,
                             const std::vector<int>& train_rows, const EffortTrainOptions& options,
                             EffortSelection& selection) {
  const std::vector<int> validation =
      choose_validation_rows(set, train_rows, mix_seed(options.seed, 200));
  std::vector<int> jobs_hidden(kEffortFactorCount, 0);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    EffortFactorSelection& sel = selection.factor[f];
    sel.pca = options.pca;
    if (options.pca) {
      sel.pca_model =
          fit_pca(take_cols(take_rows(x, train_rows), sel.features), options.pca_variance);
    } else {
      sel.pca_model = Pca();
    }
  }
  run_parallel_jobs(kEffortFactorCount, options.threads, [&](int f) {
    EffortFactorSelection& sel = selection.factor[f];
    if (options.fixed_hidden > 0) {
      sel.hidden = options.fixed_hidden;
      sel.park_probe_hidden = 0;
      return;
    }
    EffortFactorSelection probe = sel;
    probe.hidden = options.park_probe_hidden;
    EffortTrainOptions probe_options = options;
    probe_options.restarts = options.park_probe_restarts;
    const MlpFit fit =
        train_effort_net(probe, x, {}, set, static_cast<EffortFactor>(f), train_rows, validation,
                         probe_options, mix_seed(options.seed, 210, static_cast<std::uint64_t>(f)));
    const int h = park_hidden_count(fit.net, options.park_variance);
    sel.hidden = std::clamp(h, options.min_hidden, options.park_probe_hidden);
    sel.park_probe_hidden = options.park_probe_hidden;
  });
}

EffortSelection select_effort_features(const EffortTrainingSet& set, const Eigen::MatrixXd& x,
                                       const std::vector<int>& train_rows,
                                       const EffortTrainOptions& options,
                                       const EffortProgress& progress) {
  ProgressSink sink(progress);
  const int features = static_cast<int>(x.cols());
  const Eigen::MatrixXd xt = take_rows(x, train_rows);
  EffortSelection selection;
  const auto folds = inner_folds(set, train_rows, mix_seed(options.seed, 110));
  std::vector<int> grid;
  for (int k : options.k_grid) {
    if (k >= 1 && k <= features) grid.push_back(k);
  }
  if (grid.empty()) grid.push_back(features);

  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    const std::string name = effort_factor_name(factor);
    EffortFactorSelection& sel = selection.factor[f];
    const auto t0 = std::chrono::steady_clock::now();
    sel.saliency = subset_saliency(
        xt, factor_labels(set, train_rows, factor), kEffortElementCount, options.saliency,
        mix_seed(options.seed, 100, static_cast<std::uint64_t>(f)), options.threads);
    sel.ranked = rank_by_saliency(sel.saliency);
    sink.line("selection: " + name + " saliency done (" +
              std::to_string(static_cast<int>(seconds_since(t0))) + " s)");

    if (options.fixed_k > 0) {
      sel.k = std::min(options.fixed_k, features);
    } else {
      // Accuracy vs K: for each K and inner fold, nets on the K most salient features.
      const int jobs = static_cast<int>(grid.size() * folds.size());
      std::vector<int> correct(static_cast<std::size_t>(jobs), 0);
      EffortTrainOptions curve = options;
      curve.restarts = options.k_curve_restarts;
      run_parallel_jobs(jobs, options.threads, [&](int job) {
        const std::size_t gi = static_cast<std::size_t>(job) / folds.size();
        const std::size_t fi = static_cast<std::size_t>(job) % folds.size();
        EffortFactorSelection probe;
        probe.features.assign(sel.ranked.begin(), sel.ranked.begin() + grid[gi]);
        probe.k = grid[gi];
        probe.hidden = options.k_curve_hidden;
        const std::vector<int>& test = folds[fi];
        std::vector<int> inner_train;
        for (int r : train_rows) {
          if (!std::binary_search(test.begin(), test.end(), r)) inner_train.push_back(r);
        }
        const std::vector<int> validation =
            choose_validation_rows(set, inner_train, mix_seed(options.seed, 120, fi));
        const MlpFit fit =
            train_effort_net(probe, x, {}, set, factor, inner_train, validation, curve,
                             mix_seed(options.seed, 130, static_cast<std::uint64_t>(f), gi, fi));
        const Eigen::MatrixXd out =
            mlp_forward(fit.net, take_rows(factor_inputs(probe, x, {}), test));
        correct[static_cast<std::size_t>(job)] =
            count_correct(out, factor_labels(set, test, factor));
      });
      sel.k_grid = grid;
      sel.k_accuracy.assign(grid.size(), 0.0);
      for (std::size_t gi = 0; gi < grid.size(); ++gi) {
        int sum = 0;
        for (std::size_t fi = 0; fi < folds.size(); ++fi) sum += correct[gi * folds.size() + fi];
        sel.k_accuracy[gi] = static_cast<double>(sum) / static_cast<double>(train_rows.size());
      }
      const int w = std::max(0, options.k_curve_smoothing);
      double best = -1.0;
      for (std::size_t gi = 0; gi < grid.size(); ++gi) {
        double sum = 0.0;
        int n = 0;
        for (int d = -w; d <= w; ++d) {
          const long g = static_cast<long>(gi) + d;
          if (g < 0 || g >= static_cast<long>(grid.size())) continue;
          sum += sel.k_accuracy[static_cast<std::size_t>(g)];
          ++n;
        }
        const double smoothed = sum / n;
        if (smoothed > best + 1e-12) {
          best = smoothed;
          sel.k = grid[gi];
        }
      }
      sink.line("selection: " + name + " accuracy vs K over " + std::to_string(grid.size()) +
                " K x " + std::to_string(folds.size()) +
                " folds, apex K = " + std::to_string(sel.k) + " (" +
                std::to_string(static_cast<int>(seconds_since(t0))) + " s)");
    }
    sel.features.assign(sel.ranked.begin(), sel.ranked.begin() + sel.k);
  }
  refit_effort_pca_hidden(set, x, train_rows, options, selection);
  std::set<int> all;
  for (const EffortFactorSelection& sel : selection.factor)
    all.insert(sel.features.begin(), sel.features.end());
  selection.union_features.assign(all.begin(), all.end());
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactorSelection& sel = selection.factor[f];
    sink.line(
        std::string("selection: ") + effort_factor_name(static_cast<EffortFactor>(f)) +
        " K = " + std::to_string(sel.k) +
        (sel.pca ? ", PCA " + std::to_string(sel.pca_model.kept()) : std::string(", no PCA")) +
        ", hidden " + std::to_string(sel.hidden));
  }
  return selection;
}

EffortTrainedModel train_effort_model(const EffortTrainingSet& set,
                                      const EffortTrainOptions& options,
                                      const EffortProgress& progress) {
  if (options.max_shift < 0 || options.max_shift > set.max_shift) {
    throw std::invalid_argument("train_effort_model: max shift " +
                                std::to_string(options.max_shift) + " beyond the data's padding " +
                                std::to_string(set.max_shift));
  }
  if (set.clip_count() < 2) throw std::invalid_argument("train_effort_model: fewer than 2 clips");
  ProgressSink sink(progress);
  EffortTrainedModel model;
  model.options = options;
  const std::vector<int> all = rows_except(set.clip_count(), {});
  const auto t0 = std::chrono::steady_clock::now();
  model.scaling =
      fit_effort_scaling(set.unshifted, set.group, all, options.per_group_standardization);
  const Eigen::MatrixXd xs = model.scaling.apply(set.unshifted, set.group, {});
  model.selection = select_effort_features(set, xs, all, options, progress);
  model.selection_seconds = seconds_since(t0);
  model.validation_rows = choose_validation_rows(set, all, mix_seed(options.seed, 300));

  const auto t1 = std::chrono::steady_clock::now();
  const int s = options.max_shift;
  const int shifts = effort_shift_count(s);
  const std::vector<int>& columns = model.selection.union_features;
  std::vector<Eigen::MatrixXd> standardised(static_cast<std::size_t>(shifts));
  run_parallel_jobs(shifts, options.threads, [&](int k) {
    const int i = k / (2 * s + 1) - s;
    const int j = k % (2 * s + 1) - s;
    standardised[static_cast<std::size_t>(k)] =
        model.scaling.apply(set.features(i, j, columns), set.group, columns);
  });
  sink.line("nets: features of " + std::to_string(shifts) + " shifts ready (" +
            std::to_string(static_cast<int>(seconds_since(t1))) + " s)");
  for (auto& n : model.nets) n.resize(static_cast<std::size_t>(shifts));
  const int jobs = shifts * kEffortFactorCount;
  sink.reset();
  run_parallel_jobs(jobs, options.threads, [&](int job) {
    const int k = job / kEffortFactorCount;
    const int f = job % kEffortFactorCount;
    model.nets[f][static_cast<std::size_t>(k)] = train_effort_net(
        model.selection.factor[f], standardised[static_cast<std::size_t>(k)], columns, set,
        static_cast<EffortFactor>(f), all, model.validation_rows, options,
        mix_seed(options.seed, 400, static_cast<std::uint64_t>(f), static_cast<std::uint64_t>(k)));
    sink.tick("nets: trained (factor x shift)", jobs, std::max(1, jobs / 20));
  });
  model.nets_seconds = seconds_since(t1);
  return model;
}

}  // namespace labanseg
