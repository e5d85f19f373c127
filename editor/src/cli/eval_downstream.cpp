#include "eval_downstream.h"

#include <cstdio>

namespace labanseg::cli {
namespace {

std::string base_name(const std::string& path) {
  return path.substr(path.find_last_of('/') + 1);
}

std::string percent(int num, int den) {
  if (den == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * num / den);
  return buf;
}

nlohmann::json counts_json(const DownstreamCounts& c) {
  return {{"segments", c.segments},
          {"scored", c.scored},
          {"correct", c.correct},
          {"rate", c.scored ? nlohmann::json(c.rate()) : nlohmann::json(nullptr)},
          {"spans", c.spans},
          {"spans_recognised", c.spans_recognised},
          {"span_rate", c.spans ? nlohmann::json(c.span_rate()) : nlohmann::json(nullptr)}};
}

}  // namespace

DownstreamReport run_downstream(const std::vector<EvalTake>& takes,
                                const std::vector<std::string>& methods,
                                const std::vector<MethodParams>& params,
                                const MethodContext& context) {
  DownstreamReport report;
  std::vector<RelationalTracks> features;
  std::vector<std::vector<double>> samples;
  std::vector<std::string> labels;
  for (const EvalTake& t : takes) {
    features.push_back(relational_tracks(t.tracks));
    append_manual_samples(features.back(), t.truth, t.tracks.fps, samples, labels);
  }
  if (samples.empty()) {
    report.note =
        "no manual span has a label (truth CSV without a label column): nothing to train on";
    return report;
  }
  const DownstreamClassifier classifier = train_downstream_classifier(samples, labels, {});
  report.trained = true;
  report.classes = classifier.classes;
  report.training_spans = static_cast<int>(samples.size());

  auto add_column = [&](const std::string& name, const auto& segments_of) {
    report.columns.push_back(name);
    report.per_take.emplace_back();
    report.total.emplace_back();
    for (std::size_t k = 0; k < takes.size(); ++k) {
      const DownstreamCounts c = score_downstream(classifier, features[k], takes[k].truth,
                                                  segments_of(takes[k]), takes[k].tracks.fps);
      report.per_take.back().push_back(c);
      report.total.back() += c;
    }
  };
  add_column("manual", [](const EvalTake& t) { return truth_as_segments(t.truth, t.tracks.fps); });
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const auto method = make_method(methods[m]);
    add_column(methods[m], [&](const EvalTake& t) {
      SegmentationInput input;
      input.take = &t.take;
      input.tracks = &t.tracks;
      input.effort_model = context.effort_model;
      input.threads = context.threads;
      return method->segment(input, params[m]);
    });
  }
  return report;
}

void print_downstream(const DownstreamReport& report, const std::vector<EvalTake>& takes) {
  std::printf("\nDownstream classification (paper 5.2, Table 4)\n");
  if (!report.trained) {
    std::printf("  skipped: %s\n", report.note.c_str());
    return;
  }
  std::string classes;
  for (const std::string& c : report.classes) classes += (classes.empty() ? "" : ", ") + c;
  std::printf(
      "classifier: %d relational features, 12 hidden sigmoid units, 500 epochs, learning rate 0.3, "
      "momentum 0.2; trained on %d labelled manual span(s) of these takes, %zu class(es): %s\n"
      "rate: share of the automatic segments that overlap a labelled span and get its label "
      "(scored/correct below); \"manual\" classifies the training spans themselves\n\n",
      relational_feature_count(), report.training_spans, report.classes.size(), classes.c_str());
  std::printf("%-30s", "");
  for (const std::string& c : report.columns) std::printf(" %10s", c.c_str());
  std::printf("\n");
  auto row = [&](const std::string& label, auto cell) {
    std::printf("%-30s", label.substr(0, 30).c_str());
    for (std::size_t c = 0; c < report.columns.size(); ++c) std::printf(" %10s", cell(c).c_str());
    std::printf("\n");
  };
  for (std::size_t k = 0; k < takes.size(); ++k) {
    row(base_name(takes[k].path), [&](std::size_t c) {
      const DownstreamCounts& d = report.per_take[c][k];
      return percent(d.correct, d.scored);
    });
  }
  row(takes.size() > 1 ? "All takes" : "All (this take)",
      [&](std::size_t c) { return percent(report.total[c].correct, report.total[c].scored); });
  row("Segments scored", [&](std::size_t c) {
    return std::to_string(report.total[c].scored) + "/" + std::to_string(report.total[c].segments);
  });
  row("Segments correct", [&](std::size_t c) { return std::to_string(report.total[c].correct); });
  row("Spans recognised", [&](std::size_t c) {
    return percent(report.total[c].spans_recognised, report.total[c].spans);
  });
}

void print_relational_feature_table() {
  int k = 0;
  for (const RelationalFeature& f : relational_feature_list())
    std::printf("| %d | `%s` | %s%s |\n", ++k, f.name.c_str(), f.rule.c_str(),
                f.needs_legs ? " (legs)" : "");
}

nlohmann::json downstream_json(const DownstreamReport& report, const std::vector<EvalTake>& takes) {
  nlohmann::json j;
  j["trained"] = report.trained;
  if (!report.trained) {
    j["note"] = report.note;
    return j;
  }
  j["classes"] = report.classes;
  j["training_spans"] = report.training_spans;
  j["features"] = relational_feature_count();
  nlohmann::json cols = nlohmann::json::array();
  for (std::size_t c = 0; c < report.columns.size(); ++c) {
    nlohmann::json col = counts_json(report.total[c]);
    col["method"] = report.columns[c];
    nlohmann::json per = nlohmann::json::array();
    for (std::size_t k = 0; k < takes.size(); ++k) {
      nlohmann::json p = counts_json(report.per_take[c][k]);
      p["take"] = takes[k].path;
      per.push_back(p);
    }
    col["per_take"] = per;
    cols.push_back(col);
  }
  j["columns"] = cols;
  return j;
}

}  // namespace labanseg::cli
