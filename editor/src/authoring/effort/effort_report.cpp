#include "labanseg/authoring/effort/effort_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/picture/png_plot.h"

namespace labanseg {
namespace {

// Paper Table 2 and Sect. 4.1 figures, in factor order Space, Time, Weight, Flow.
constexpr double kPaperLoo[kEffortFactorCount] = {90.3, 95.8, 91.7, 91.7};
constexpr int kPaperK[kEffortFactorCount] = {84, 72, 75, 57};
constexpr int kPaperPca[kEffortFactorCount] = {36, 23, 33, 25};
constexpr int kPaperHidden[kEffortFactorCount] = {3, 3, 5, 8};

const char* factor_title(int f) {
  static const char* const kTitles[] = {"Space", "Time", "Weight", "Flow"};
  return kTitles[f];
}

std::string pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f %%", 100.0 * v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// "| 86.5 % | 93.9 % | ... | mean |" for one result.
std::string accuracy_row(const std::string& name, const EffortCvResult& r) {
  std::string row = "| " + name + " |";
  for (int f = 0; f < kEffortFactorCount; ++f) row += " " + pct(r.accuracy(f)) + " |";
  return row + " **" + pct(r.mean_accuracy()) + "** |\n";
}

std::string confusion_block(const EffortCvResult& r) {
  std::ostringstream md;
  md << "| factor | true \\ largest output | "
     << "indulging | neutral | condensing | correct (rule) | majority class |\n";
  md << "|---|---|---|---|---|---|---|\n";
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    for (int t = 0; t < kEffortElementCount; ++t) {
      md << "| " << (t == 0 ? factor_title(f) : "") << " | " << effort_element_name(factor, t)
         << " |";
      for (int p = 0; p < kEffortElementCount; ++p) {
        const int n = r.confusion[f][t][p];
        md << " " << (p == t ? "**" + std::to_string(n) + "**" : std::to_string(n)) << " |";
      }
      if (t == 0) {
        md << " " << pct(r.accuracy(f)) << " (" << r.correct[f] << "/" << r.clips << ") | "
           << pct(r.majority_rate(f)) << " |\n";
      } else {
        md << " | |\n";
      }
    }
  }
  return md.str();
}

std::string per_action_block(const EffortCvResult& r) {
  std::ostringstream md;
  md << "| held-out action | clips |";
  for (int f = 0; f < kEffortFactorCount; ++f) md << " " << factor_title(f) << " |";
  md << " mean |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t g = 0; g < r.group_names.size(); ++g) {
    md << "| " << r.group_names[g] << " | " << r.group_clips[g] << " |";
    double sum = 0;
    for (int f = 0; f < kEffortFactorCount; ++f) {
      const double a = r.group_clips[g]
                           ? static_cast<double>(r.group_correct[g][static_cast<std::size_t>(f)]) /
                                 r.group_clips[g]
                           : 0.0;
      sum += a;
      md << " " << pct(a) << " |";
    }
    md << " " << pct(sum / kEffortFactorCount) << " |\n";
  }
  return md.str();
}

void write_plots(const EffortTrainedModel& trained, const std::string& saliency_png,
                 const std::string& curve_png) {
  LinePlotSpec sal;
  sal.title = "Sorted feature saliency (Ruck et al. 1990, mean over random subsets)";
  sal.x_label = "feature rank (most salient first, log scale)";
  sal.y_label = "saliency / mean subset saliency";
  sal.log_x = true;
  LinePlotSpec curve;
  curve.title = "Accuracy vs number of most salient features (inner leave-one-action-out)";
  curve.x_label = "number of input features K";
  curve.y_label = "accuracy (correct output > sum of the others)";
  curve.y_min = 0.0;
  curve.y_max = 1.0;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactorSelection& sel = trained.selection.factor[f];
    PlotSeries s;
    s.label = factor_title(f);
    s.color = plot_palette(f);
    for (std::size_t i = 0; i < sel.ranked.size(); ++i) {
      s.x.push_back(static_cast<double>(i + 1));
      s.y.push_back(sel.saliency[static_cast<std::size_t>(sel.ranked[i])]);
    }
    sal.series.push_back(s);
    PlotSeries c;
    c.label = std::string(factor_title(f)) + " (K = " + std::to_string(sel.k) + ")";
    c.color = plot_palette(f);
    c.markers = true;
    for (std::size_t i = 0; i < sel.k_grid.size(); ++i) {
      c.x.push_back(sel.k_grid[i]);
      c.y.push_back(sel.k_accuracy[i]);
    }
    curve.series.push_back(c);
    curve.markers.push_back(PlotMarker{static_cast<double>(sel.k), plot_palette(f), ""});
  }
  render_line_plot(sal).write_png(saliency_png);
  render_line_plot(curve).write_png(curve_png);
}

}  // namespace

void write_effort_report(const EffortTrainingSet& set, const EffortTrainOptions& options,
                         const EffortReportInputs& inputs, const std::string& markdown_path,
                         const EffortProgress& progress) {
  if (inputs.trained == nullptr)
    throw std::invalid_argument("write_effort_report: no training run");
  const EffortTrainedModel& trained = *inputs.trained;
  namespace fs = std::filesystem;
  const fs::path md_path(markdown_path);
  const fs::path dir = md_path.has_parent_path() ? md_path.parent_path() : fs::path(".");
  const std::string stem = md_path.stem().string();
  const std::string saliency_png = stem + "_saliency.png";
  const std::string curve_png = stem + "_accuracy_vs_k.png";
  std::error_code ec;
  fs::create_directories(dir, ec);
  write_plots(trained, (dir / saliency_png).string(), (dir / curve_png).string());

  // The four configurations of the ablation; the default is per-action standardisation
  // without PCA. Selections (saliency ranking, K) are learned once per standardisation mode
  // and protocol fold, then reused with and without PCA.
  EffortTrainOptions cv = options;
  cv.restarts = inputs.report_restarts;
  struct Config {
    bool standardize, pca;
    EffortCvResult loo, loao;
  };
  Config configs[4] = {
      {true, false, {}, {}}, {true, true, {}, {}}, {false, false, {}, {}}, {false, true, {}, {}}};
  const bool default_std = options.per_group_standardization;
  for (int mode = 0; mode < 2; ++mode) {
    const bool standardize = mode == 0;
    EffortTrainOptions o = cv;
    o.per_group_standardization = standardize;
    o.pca = false;
    const EffortSelection* loo_selection =
        (standardize == default_std && !options.pca) ? &trained.selection : nullptr;
    if (progress)
      progress(std::string("report: leave-one-out, ") +
               (standardize ? "per-action standardisation" : "training-set standardisation"));
    Config& plain = configs[standardize ? 0 : 2];
    Config& with_pca = configs[standardize ? 1 : 3];
    plain.loo = effort_leave_one_out(set, o, loo_selection, progress);
    if (progress) progress("report: leave-one-action-out");
    plain.loao = effort_leave_one_action_out(set, o, nullptr, progress);
    o.pca = true;
    if (progress) progress("report: the same with PCA");
    with_pca.loo = effort_leave_one_out(set, o, &plain.loo.selections[0], progress);
    with_pca.loao = effort_leave_one_action_out(set, o, &plain.loao.selections, progress);
  }
  const Config& best = configs[default_std ? (options.pca ? 1 : 0) : (options.pca ? 3 : 2)];

  std::ostringstream md;
  md << "# Effort classifier: training and cross-validation\n\n";
  md << "Generated by `"
     << (inputs.command.empty()
             ? "labanseg train --out assets/models/effort.lsm --report docs/effort.md"
             : inputs.command)
     << "` (paper 4.1-4.2; DESIGN.md method steps 5-8). Do not edit by hand.\n\n";
  md << "Corpus: `data/perform-effort`, " << set.clip_count() << " clips of "
     << set.group_names.size() << " actions (";
  for (std::size_t g = 0; g < set.group_names.size(); ++g)
    md << (g ? ", " : "") << set.group_names[g];
  md << "), " << set.feature_count
     << " bank features per clip. Labels are the PERFORM stylisation "
        "settings in the file names (-1 indulging, 0 neutral, +1 condensing).\n\n";

  md << "## Accuracy (paper Table 2 layout)\n\n";
  md << "Correct when the correct output exceeds the sum of the other two. Default configuration: "
     << (default_std ? "per-action standardisation" : "training-set standardisation") << ", "
     << (options.pca ? "PCA at 95 %" : "no PCA") << ", " << inputs.report_restarts
     << " restarts per net.\n\n";
  md << "| | Space | Time | Weight | Flow | Average |\n|---|---|---|---|---|---|\n";
  md << "| paper, leave-one-out (288 expert clips) |";
  double paper_mean = 0;
  for (double v : kPaperLoo) {
    md << " " << fixed(v, 1) << " % |";
    paper_mean += v / kEffortFactorCount;
  }
  md << " **" << fixed(paper_mean, 1) << " %** |\n";
  md << accuracy_row("ours, leave-one-out", best.loo);
  md << accuracy_row("ours, leave-one-action-out", best.loao);
  md << "| majority class (always answer the most common element) |";
  for (int f = 0; f < kEffortFactorCount; ++f) md << " " << pct(best.loo.majority_rate(f)) << " |";
  md << " "
     << pct((best.loo.majority_rate(0) + best.loo.majority_rate(1) + best.loo.majority_rate(2) +
             best.loo.majority_rate(3)) /
            4)
     << " |\n\n";

  md << "Protocols. *Leave-one-out*: standardisation and feature selection (saliency ranking, K, "
        "hidden size) learned once on all clips, as the paper's protocol reads; the nets "
        "(validation set, restarts, early stopping) retrained without the held-out clip. The "
        "selection saw the held-out label, so this figure is optimistic. *Leave-one-action-out*: "
        "everything — statistics, saliency, K, PCA, hidden size, validation set, nets — learned on "
        "four actions and tested on the fifth; the held-out action is standardised over its own "
        "clips (features only, no labels), as takes are at test time.\n\n";

  md << "### Confusion matrices, leave-one-out\n\nRows: true element; columns: the largest output. "
        "\"correct (rule)\" uses the stricter sum rule.\n\n"
     << confusion_block(best.loo) << "\n";
  md << "### Confusion matrices, leave-one-action-out\n\n" << confusion_block(best.loao) << "\n";
  md << "### Leave-one-action-out per held-out action\n\n" << per_action_block(best.loao) << "\n";

  md << "## Ablation: the paper's steps\n\n";
  md << "Mean accuracy over the four factors (per factor: Space / Time / Weight / Flow).\n\n";
  md << "| standardisation | PCA 95 % | leave-one-out | leave-one-action-out "
        "|\n|---|---|---|---|\n";
  for (const Config& c : configs) {
    auto cell = [](const EffortCvResult& r) {
      std::string s = "**" + pct(r.mean_accuracy()) + "** (";
      for (int f = 0; f < kEffortFactorCount; ++f)
        s += (f ? " / " : "") + fixed(100.0 * r.accuracy(f), 1);
      return s + ")";
    };
    md << "| " << (c.standardize ? "per action (train) / over the takes (test)" : "training set")
       << " | " << (c.pca ? "yes" : "no") << " | " << cell(c.loo) << " | " << cell(c.loao)
       << " |\n";
  }
  md << "\nThe default is the row that generalises best to a new action (leave-one-action-out); "
        "`labanseg train --pca` and `--no-standardize` select the paper's steps.\n\n";

  md << "## Selected sizes beside the paper's\n\n";
  md << "Learned on all clips (the default model). PCA components are those of the PCA ablation "
        "(95 % of the variance of the K standardised features); hidden units by Park et al.'s "
        "rule (PCA of the hidden weights of a "
     << trained.options.park_probe_hidden << "-unit net, 98 % of the variance).\n\n";
  md << "| | Space | Time | Weight | Flow |\n|---|---|---|---|---|\n";
  md << "| K at the apex, paper | " << kPaperK[0] << " | " << kPaperK[1] << " | " << kPaperK[2]
     << " | " << kPaperK[3] << " |\n";
  md << "| K at the apex, ours |";
  for (const auto& sel : trained.selection.factor) md << " " << sel.k << " |";
  md << "\n| PCA at 95 %, paper | " << kPaperPca[0] << " | " << kPaperPca[1] << " | "
     << kPaperPca[2] << " | " << kPaperPca[3] << " |\n";
  md << "| PCA at 95 %, ours |";
  const EffortSelection& pca_sel = configs[default_std ? 1 : 3].loo.selections[0];
  for (const auto& sel : pca_sel.factor) md << " " << sel.pca_model.kept() << " |";
  md << "\n| hidden units, paper | " << kPaperHidden[0] << " | " << kPaperHidden[1] << " | "
     << kPaperHidden[2] << " | " << kPaperHidden[3] << " |\n";
  md << "| hidden units, ours (no PCA) |";
  for (const auto& sel : trained.selection.factor) md << " " << sel.hidden << " |";
  md << "\n| hidden units, ours (with PCA) |";
  for (const auto& sel : pca_sel.factor) md << " " << sel.hidden << " |";
  md << "\n\nUnion of the selected features (the model's inputs): "
     << trained.selection.union_features.size() << " (paper: 259).\n\n";
  md << "K chosen in each leave-one-action-out fold (held-out action: Space / Time / Weight / "
        "Flow): ";
  for (std::size_t g = 0; g < best.loao.selections.size(); ++g) {
    const EffortSelection& s = best.loao.selections[g];
    md << (g ? "; " : "") << set.group_names[g] << " " << s.factor[0].k << " / " << s.factor[1].k
       << " / " << s.factor[2].k << " / " << s.factor[3].k;
  }
  md << ".\n\n";
  md << "The 10 most salient features per factor:\n\n";
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactorSelection& sel = trained.selection.factor[f];
    md << "- " << factor_title(f) << ": ";
    for (int i = 0; i < std::min<int>(10, static_cast<int>(sel.ranked.size())); ++i) {
      md << (i ? ", " : "") << "`"
         << set.feature_names[static_cast<std::size_t>(sel.ranked[static_cast<std::size_t>(i)])]
         << "`";
    }
    md << "\n";
  }
  md << "\n## Plots\n\n";
  md << "Sorted saliency (paper Fig. 2):\n\n![sorted saliency](" << saliency_png << ")\n\n";
  md << "Accuracy vs number of most salient features, the chosen K dashed (paper Fig. 3). Each "
        "point "
        "is the accuracy of nets with "
     << trained.options.k_curve_hidden << " hidden units and " << trained.options.k_curve_restarts
     << " restarts, cross-validated by leaving one action out of the training clips; K is the "
        "apex of the curve smoothed over "
     << 2 * trained.options.k_curve_smoothing + 1 << " grid points.\n\n![accuracy vs K]("
     << curve_png << ")\n\n";

  md << "## Method details\n\n";
  md << "- Arms: each clip is classified on the arm that performs the action — the arm whose wrist "
        "path in the body frame is longest over the clip (";
  if (set.arm.size() == static_cast<std::size_t>(set.clip_count())) {
    md << "left arm in ";
    for (std::size_t g = 0; g < set.group_names.size(); ++g) {
      int left = 0, total = 0;
      for (int c = 0; c < set.clip_count(); ++c) {
        if (set.group[static_cast<std::size_t>(c)] != static_cast<int>(g)) continue;
        ++total;
        left += set.arm[static_cast<std::size_t>(c)] == Limb::kLeftArm ? 1 : 0;
      }
      md << (g ? ", " : "") << left << "/" << total << " " << set.group_names[g];
    }
  }
  md << "); a left arm is mirrored to a right arm (limb.h).\n";
  md << "- Standardisation: z-scores per feature within each action (training); at test time over "
        "the takes being classified (`labanseg effort A.bvh B.bvh ...`), or a take's candidate "
        "windows when segmenting. One take alone falls back to the training set's statistics.\n";
  md << "- Saliency: " << options.saliency.rounds << " rounds; each round shuffles the "
     << set.feature_count << " features into subsets of " << options.saliency.subset_size
     << " and trains a " << options.saliency.hidden << "-hidden-unit net on each for "
     << options.saliency.mlp.max_epochs
     << " epochs; a feature's saliency is the mean over its subsets of sum_k |dy_k/dx_i| over the "
        "training clips, divided by the subset's mean.\n";
  md << "- Nets: inputs -> H sigmoid -> 3 sigmoid outputs, targets 0/1, backpropagation of the "
        "cross entropy (Adam steps, L2 "
     << options.mlp.weight_decay
     << "), early stopping on the 12-clip validation "
        "set (an indulging, neutral and condensing clip per factor, drawn from the training clips) "
        "with patience "
     << options.mlp.patience << " (at most " << options.mlp.max_epochs << " epochs), "
     << options.restarts << " restarts keeping the lowest validation error (errors, then loss).\n";
  md << "- Shift ensemble: " << effort_shift_count(options.max_shift)
     << " classifiers, start/end moved by "
        "i, j in [-"
     << options.max_shift << ", " << options.max_shift
     << "] frames; isolated clips padded "
        "by holding their first/last pose; selection, standardisation (and PCA) shared; PCA folded "
        "into "
        "the first layer of the built model.\n";
  md << "- Determinism: every job (factor, shift, restart, fold) draws from its own seed mixed "
        "from "
        "`--seed`; the model file is the same whatever the thread count.\n\n";

  md << "## Cost\n\n";
  md << "Training the default model (loading " << set.clip_count() << " clips, selection, "
     << effort_shift_count(options.max_shift) << " x 4 nets x " << options.restarts
     << " restarts) took " << fixed(inputs.train_seconds, 0) << " s wall (selection "
     << fixed(trained.selection_seconds, 0) << " s, nets " << fixed(trained.nets_seconds, 0)
     << " s) with " << options.threads
     << " threads on a shared 2-core machine; target <= 600 s. The cross-validations "
        "of this report took ";
  double cv_seconds = 0;
  for (const Config& c : configs) cv_seconds += c.loo.seconds + c.loao.seconds;
  md << fixed(cv_seconds, 0) << " s.\n";

  std::ofstream out(md_path, std::ios::trunc);
  if (!out) throw InputError::in_file(markdown_path, "cannot open for writing");
  out << md.str();
  if (!out) throw InputError::in_file(markdown_path, "write failed");
}

}  // namespace labanseg
