// The downstream check of the paper's 5.2 (Table 4): a motion classifier trained on manually
// segmented motions is applied to each method's segments; boundaries close to the manual ones
// give the classifier what it was trained on, so its classification rate measures them.
//
// Classifier: Müller–Röder relational features (relational_features.h) averaged over the
// segment's frames -> a net of 12 hidden sigmoid units, one sigmoid output per class, trained
// by backpropagation for 500 epochs at learning rate 0.3 and momentum 0.2 (the paper's
// numbers, which are the defaults of Weka's MultilayerPerceptron; we follow that trainer where
// the paper is silent: inputs scaled to [-1, 1] by the training minimum and maximum, weights
// uniform in +-0.05, squared error, one update per sample in an order shuffled once from the
// seed, 0/1 targets, the largest output wins). The net is effort_mlp.h's MlpNet evaluated by
// mlp_forward; only the training rule differs from train_mlp (per-sample momentum steps on
// squared error, no early stopping), so it is written here.
//
// Labels: the truth CSV's `label` column; spans without a label are not used.
// Scoring: each automatic segment gets the label of the labelled manual span it overlaps most
// (in seconds; ties: the earlier span); a segment overlapping none (a gap of unlabelled truth)
// is not scored. Classification rate = correctly classified share of the scored segments. The
// paper's per-motion reading is reported beside it: for every labelled manual span, the
// automatic segment overlapping it most is classified ("spans recognised"; a span no segment
// overlaps counts as missed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "labanseg/authoring/effort/effort_mlp.h"
#include "labanseg/authoring/evaluation/relational_features.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

struct DownstreamOptions {
  int hidden = 12;
  int epochs = 500;
  double learning_rate = 0.3;
  double momentum = 0.2;
  std::uint64_t seed = 1;
};

struct DownstreamClassifier {
  std::vector<std::string> classes;  // one per output, sorted
  MlpNet net;
  Eigen::VectorXd lo, hi;  // per input: training minimum and maximum (scaled to [-1, 1])

  // Index into `classes` of the largest output for one feature vector (relational means).
  int classify(const std::vector<double>& features) const;
};

// Backpropagation as described above: `x` samples x inputs (already scaled), `labels` in
// [0, classes). Deterministic for a seed. Throws std::invalid_argument for empty or
// inconsistent data.
MlpNet train_backprop(const Eigen::MatrixXd& x, const std::vector<int>& labels, int classes,
                      const DownstreamOptions& options);

// Trains on feature vectors (all of one size) with string labels (classes are the distinct
// labels). Throws InputError when there are no samples.
DownstreamClassifier train_downstream_classifier(const std::vector<std::vector<double>>& features,
                                                 const std::vector<std::string>& labels,
                                                 const DownstreamOptions& options);

// One take's training samples: the relational means of every labelled span (start/end in
// seconds converted to 30 Hz frames of `features`).
void append_manual_samples(const RelationalTracks& features, const std::vector<TruthSpan>& truth,
                           double fps, std::vector<std::vector<double>>& samples,
                           std::vector<std::string>& labels);

// Index of the labelled span of `truth` overlapping [start_s, end_s] most, or -1.
int most_overlapping_span(const std::vector<TruthSpan>& truth, double start_s, double end_s);

struct DownstreamCounts {
  int segments = 0;          // automatic segments
  int scored = 0;            // of those, overlapping a labelled manual span
  int correct = 0;           // of the scored, classified as that span's label
  int spans = 0;             // labelled manual spans
  int spans_recognised = 0;  // spans whose most-overlapping segment is classified as them
  double rate() const { return scored > 0 ? static_cast<double>(correct) / scored : 0.0; }
  double span_rate() const {
    return spans > 0 ? static_cast<double>(spans_recognised) / spans : 0.0;
  }
  DownstreamCounts& operator+=(const DownstreamCounts& o);
};

// Scores `segments` (30 Hz frames of `features`, `fps` their rate) against the labelled spans.
DownstreamCounts score_downstream(const DownstreamClassifier& classifier,
                                  const RelationalTracks& features,
                                  const std::vector<TruthSpan>& truth,
                                  const std::vector<Segment>& segments, double fps = 30.0);

// The manual spans themselves as segments (the classifier's own training accuracy: the
// ceiling every method is compared with).
std::vector<Segment> truth_as_segments(const std::vector<TruthSpan>& truth, double fps = 30.0);

}  // namespace labanseg
