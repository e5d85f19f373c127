#include "labanseg/authoring/effort/effort_cross_validation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>

#include "labanseg/authoring/effort/effort_parallel.h"

namespace labanseg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Fills the counts of `r` from its outputs.
void tally(const EffortTrainingSet& set, EffortCvResult& r) {
  r.clips = set.clip_count();
  r.group_names = set.group_names;
  r.group_correct.assign(set.group_names.size(), {0, 0, 0, 0});
  r.group_clips.assign(set.group_names.size(), 0);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    int counts[kEffortElementCount] = {};
    for (const EffortLabels& l : set.labels) ++counts[l[static_cast<std::size_t>(f)]];
    r.majority[f] = *std::max_element(counts, counts + kEffortElementCount);
  }
  for (int c = 0; c < set.clip_count(); ++c) {
    const std::size_t g = static_cast<std::size_t>(set.group[static_cast<std::size_t>(c)]);
    ++r.group_clips[g];
    for (int f = 0; f < kEffortFactorCount; ++f) {
      const double* o = r.outputs[static_cast<std::size_t>(c)].data() + 3 * f;
      const int label = set.labels[static_cast<std::size_t>(c)][static_cast<std::size_t>(f)];
      const bool ok = effort_output_correct(o, kEffortElementCount, label);
      r.correct[f] += ok ? 1 : 0;
      r.group_correct[g][static_cast<std::size_t>(f)] += ok ? 1 : 0;
      ++r.confusion[f][label][effort_winner(o, kEffortElementCount)];
    }
  }
}

void store_outputs(EffortCvResult& r, const MlpFit& fit, const Eigen::MatrixXd& inputs,
                   const std::vector<int>& test_rows, int factor) {
  Eigen::MatrixXd x(static_cast<Eigen::Index>(test_rows.size()), inputs.cols());
  for (std::size_t i = 0; i < test_rows.size(); ++i)
    x.row(static_cast<Eigen::Index>(i)) = inputs.row(test_rows[i]);
  const Eigen::MatrixXd y = mlp_forward(fit.net, x);
  for (std::size_t i = 0; i < test_rows.size(); ++i) {
    for (int e = 0; e < kEffortElementCount; ++e) {
      r.outputs[static_cast<std::size_t>(test_rows[i])][static_cast<std::size_t>(3 * factor + e)] =
          y(static_cast<Eigen::Index>(i), e);
    }
  }
}

}  // namespace

double EffortCvResult::accuracy(int factor) const {
  return clips > 0 ? static_cast<double>(correct[factor]) / clips : 0.0;
}

double EffortCvResult::mean_accuracy() const {
  double sum = 0.0;
  for (int f = 0; f < kEffortFactorCount; ++f) sum += accuracy(f);
  return sum / kEffortFactorCount;
}

double EffortCvResult::majority_rate(int factor) const {
  return clips > 0 ? static_cast<double>(majority[factor]) / clips : 0.0;
}

EffortCvResult effort_leave_one_out(const EffortTrainingSet& set, const EffortTrainOptions& options,
                                    const EffortSelection* selection_in,
                                    const EffortProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  EffortCvResult r;
  r.protocol = "leave-one-out";
  const int n = set.clip_count();
  const std::vector<int> all = rows_except(n, {});
  const EffortScaling scaling =
      fit_effort_scaling(set.unshifted, set.group, all, options.per_group_standardization);
  const Eigen::MatrixXd xs = scaling.apply(set.unshifted, set.group, {});
  EffortSelection selection;
  if (selection_in) {
    selection = *selection_in;
    refit_effort_pca_hidden(set, xs, all, options, selection);
  } else {
    selection = select_effort_features(set, xs, all, options, progress);
  }
  r.outputs.assign(static_cast<std::size_t>(n), {});
  Eigen::MatrixXd inputs[kEffortFactorCount];
  for (int f = 0; f < kEffortFactorCount; ++f)
    inputs[f] = factor_inputs(selection.factor[f], xs, {});
  std::mutex mutex;
  std::atomic<int> done{0};
  const int jobs = n * kEffortFactorCount;
  run_parallel_jobs(jobs, options.threads, [&](int job) {
    const int clip = job / kEffortFactorCount;
    const int f = job % kEffortFactorCount;
    const std::vector<int> train = rows_except(n, {clip});
    const std::vector<int> validation = choose_validation_rows(
        set, train, mix_seed(options.seed, 500, static_cast<std::uint64_t>(clip)));
    const MlpFit fit = train_effort_net(
        selection.factor[f], xs, {}, set, static_cast<EffortFactor>(f), train, validation, options,
        mix_seed(options.seed, 510, static_cast<std::uint64_t>(clip),
                 static_cast<std::uint64_t>(f)));
    store_outputs(r, fit, inputs[f], {clip}, f);
    const int d = ++done;
    if (progress && (d % std::max(1, jobs / 10) == 0 || d == jobs)) {
      std::lock_guard<std::mutex> lock(mutex);
      progress("leave-one-out: " + std::to_string(d) + "/" + std::to_string(jobs) + " nets");
    }
  });
  r.selections.push_back(selection);
  tally(set, r);
  r.seconds = seconds_since(t0);
  return r;
}

EffortCvResult effort_leave_one_action_out(const EffortTrainingSet& set,
                                           const EffortTrainOptions& options,
                                           const std::vector<EffortSelection>* fold_selections,
                                           const EffortProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  EffortCvResult r;
  r.protocol = "leave-one-action-out";
  const int n = set.clip_count();
  const int groups = static_cast<int>(set.group_names.size());
  if (groups < 2) throw std::invalid_argument("leave-one-action-out needs at least two actions");
  if (fold_selections && static_cast<int>(fold_selections->size()) != groups) {
    throw std::invalid_argument("leave-one-action-out: one selection per action expected");
  }
  r.outputs.assign(static_cast<std::size_t>(n), {});
  for (int g = 0; g < groups; ++g) {
    std::vector<int> test, train;
    for (int c = 0; c < n; ++c)
      (set.group[static_cast<std::size_t>(c)] == g ? test : train).push_back(c);
    if (progress) {
      progress("leave-one-action-out: fold " + std::to_string(g + 1) + "/" +
               std::to_string(groups) + " (test " + set.group_names[static_cast<std::size_t>(g)] +
               ", " + std::to_string(test.size()) + " clips)");
    }
    EffortTrainOptions fold_options = options;
    fold_options.seed = mix_seed(options.seed, 600, static_cast<std::uint64_t>(g));
    const EffortScaling scaling =
        fit_effort_scaling(set.unshifted, set.group, train, options.per_group_standardization);
    const Eigen::MatrixXd xs = scaling.apply(set.unshifted, set.group, {});
    EffortSelection selection;
    if (fold_selections) {
      selection = (*fold_selections)[static_cast<std::size_t>(g)];
      refit_effort_pca_hidden(set, xs, train, fold_options, selection);
    } else {
      selection = select_effort_features(set, xs, train, fold_options, progress);
    }
    const std::vector<int> validation =
        choose_validation_rows(set, train, mix_seed(fold_options.seed, 610));
    run_parallel_jobs(kEffortFactorCount, options.threads, [&](int f) {
      const MlpFit fit = train_effort_net(
          selection.factor[f], xs, {}, set, static_cast<EffortFactor>(f), train, validation,
          fold_options, mix_seed(fold_options.seed, 620, static_cast<std::uint64_t>(f)));
      store_outputs(r, fit, factor_inputs(selection.factor[f], xs, {}), test, f);
    });
    r.selections.push_back(std::move(selection));
  }
  tally(set, r);
  r.seconds = seconds_since(t0);
  return r;
}

}  // namespace labanseg
