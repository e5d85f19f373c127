#include "labanseg/authoring/evaluation/downstream_classification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {
namespace {

constexpr double kInitRange = 0.05;

double uniform_pm(std::mt19937_64& rng, double range) {
  return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0) * range;
}

double sigmoid(double v) {
  return 1.0 / (1.0 + std::exp(-v));
}

int frame30(double seconds, double fps) {
  return static_cast<int>(std::lround(seconds * fps));
}

}  // namespace

DownstreamCounts& DownstreamCounts::operator+=(const DownstreamCounts& o) {
  segments += o.segments;
  scored += o.scored;
  correct += o.correct;
  spans += o.spans;
  spans_recognised += o.spans_recognised;
  return *this;
}

MlpNet train_backprop(const Eigen::MatrixXd& x, const std::vector<int>& labels, int classes,
                      const DownstreamOptions& options) {
  const int n = static_cast<int>(x.rows());
  const int d = static_cast<int>(x.cols());
  if (n == 0 || static_cast<std::size_t>(n) != labels.size() || classes < 1 || options.hidden < 1)
    throw std::invalid_argument("train_backprop: empty or inconsistent training data");
  for (int l : labels)
    if (l < 0 || l >= classes) throw std::invalid_argument("train_backprop: label out of range");
  const int h = options.hidden;
  std::mt19937_64 rng(options.seed);
  MlpNet net;
  net.w1.resize(h, d);
  net.b1.resize(h);
  net.w2.resize(classes, h);
  net.b2.resize(classes);
  for (Eigen::Index i = 0; i < net.w1.size(); ++i) net.w1.data()[i] = uniform_pm(rng, kInitRange);
  for (Eigen::Index i = 0; i < net.b1.size(); ++i) net.b1[i] = uniform_pm(rng, kInitRange);
  for (Eigen::Index i = 0; i < net.w2.size(); ++i) net.w2.data()[i] = uniform_pm(rng, kInitRange);
  for (Eigen::Index i = 0; i < net.b2.size(); ++i) net.b2[i] = uniform_pm(rng, kInitRange);

  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) {  // Fisher-Yates with our own draws (portable)
    const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(i + 1));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }

  Eigen::MatrixXd dw1 = Eigen::MatrixXd::Zero(h, d), dw2 = Eigen::MatrixXd::Zero(classes, h);
  Eigen::VectorXd db1 = Eigen::VectorXd::Zero(h), db2 = Eigen::VectorXd::Zero(classes);
  Eigen::VectorXd hid(h), out(classes), delta_out(classes), delta_hid(h);
  const double lr = options.learning_rate, mu = options.momentum;
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    for (int i : order) {
      const auto xi = x.row(i).transpose();
      hid = net.w1 * xi + net.b1;
      for (int k = 0; k < h; ++k) hid[k] = sigmoid(hid[k]);
      out = net.w2 * hid + net.b2;
      for (int c = 0; c < classes; ++c) {
        const double y = sigmoid(out[c]);
        const double t = c == labels[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
        delta_out[c] = (t - y) * y * (1.0 - y);  // -d(squared error / 2)/d(pre-activation)
      }
      delta_hid = (net.w2.transpose() * delta_out)
                      .cwiseProduct((hid.array() * (1.0 - hid.array())).matrix());
      dw2 = lr * delta_out * hid.transpose() + mu * dw2;
      db2 = lr * delta_out + mu * db2;
      dw1 = lr * delta_hid * xi.transpose() + mu * dw1;
      db1 = lr * delta_hid + mu * db1;
      net.w2 += dw2;
      net.b2 += db2;
      net.w1 += dw1;
      net.b1 += db1;
    }
  }
  return net;
}

int DownstreamClassifier::classify(const std::vector<double>& features) const {
  Eigen::MatrixXd x(1, lo.size());
  for (Eigen::Index k = 0; k < lo.size(); ++k) {
    const double range = hi[k] - lo[k];
    const double v = features[static_cast<std::size_t>(k)];
    x(0, k) = range > 1e-12 ? 2.0 * (v - lo[k]) / range - 1.0 : 0.0;
  }
  const Eigen::MatrixXd y = mlp_forward(net, x);
  return effort_winner(y.data(), static_cast<int>(y.cols()));
}

DownstreamClassifier train_downstream_classifier(const std::vector<std::vector<double>>& features,
                                                 const std::vector<std::string>& labels,
                                                 const DownstreamOptions& options) {
  if (features.empty() || features.size() != labels.size())
    throw InputError("downstream classifier: no labelled manual spans to train on");
  DownstreamClassifier c;
  c.classes = labels;
  std::sort(c.classes.begin(), c.classes.end());
  c.classes.erase(std::unique(c.classes.begin(), c.classes.end()), c.classes.end());
  const int n = static_cast<int>(features.size());
  const int d = static_cast<int>(features.front().size());
  c.lo = Eigen::VectorXd::Constant(d, std::numeric_limits<double>::infinity());
  c.hi = Eigen::VectorXd::Constant(d, -std::numeric_limits<double>::infinity());
  for (const std::vector<double>& f : features) {
    if (static_cast<int>(f.size()) != d)
      throw std::invalid_argument("train_downstream_classifier: feature vectors differ in size");
    for (int k = 0; k < d; ++k) {
      c.lo[k] = std::min(c.lo[k], f[static_cast<std::size_t>(k)]);
      c.hi[k] = std::max(c.hi[k], f[static_cast<std::size_t>(k)]);
    }
  }
  Eigen::MatrixXd x(n, d);
  std::vector<int> y(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) {
      const double range = c.hi[k] - c.lo[k];
      const double v = features[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      x(i, k) = range > 1e-12 ? 2.0 * (v - c.lo[k]) / range - 1.0 : 0.0;
    }
    y[static_cast<std::size_t>(i)] = static_cast<int>(
        std::lower_bound(c.classes.begin(), c.classes.end(), labels[static_cast<std::size_t>(i)]) -
        c.classes.begin());
  }
  c.net = train_backprop(x, y, static_cast<int>(c.classes.size()), options);
  return c;
}

void append_manual_samples(const RelationalTracks& features, const std::vector<TruthSpan>& truth,
                           double fps, std::vector<std::vector<double>>& samples,
                           std::vector<std::string>& labels) {
  for (const TruthSpan& t : truth) {
    if (t.label.empty()) continue;
    samples.push_back(features.mean_over(frame30(t.start_s, fps), frame30(t.end_s, fps)));
    labels.push_back(t.label);
  }
}

int most_overlapping_span(const std::vector<TruthSpan>& truth, double start_s, double end_s) {
  int best = -1;
  double best_overlap = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i].label.empty()) continue;
    const double overlap = std::min(end_s, truth[i].end_s) - std::max(start_s, truth[i].start_s);
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<Segment> truth_as_segments(const std::vector<TruthSpan>& truth, double fps) {
  std::vector<Segment> out;
  for (const TruthSpan& t : truth) {
    if (t.label.empty()) continue;
    Segment s;
    s.start_frame30 = frame30(t.start_s, fps);
    s.end_frame30 = frame30(t.end_s, fps);
    out.push_back(s);
  }
  return out;
}

DownstreamCounts score_downstream(const DownstreamClassifier& classifier,
                                  const RelationalTracks& features,
                                  const std::vector<TruthSpan>& truth,
                                  const std::vector<Segment>& segments, double fps) {
  DownstreamCounts counts;
  counts.segments = static_cast<int>(segments.size());
  std::vector<int> predicted(segments.size(), -1);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    predicted[i] = classifier.classify(features.mean_over(s.start_frame30, s.end_frame30));
    const int span = most_overlapping_span(truth, s.start_frame30 / fps, s.end_frame30 / fps);
    if (span < 0) continue;
    ++counts.scored;
    counts.correct += classifier.classes[static_cast<std::size_t>(predicted[i])] ==
                      truth[static_cast<std::size_t>(span)].label;
  }
  for (const TruthSpan& t : truth) {
    if (t.label.empty()) continue;
    ++counts.spans;
    int best = -1;
    double best_overlap = 0.0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const double overlap = std::min(t.end_s, segments[i].end_frame30 / fps) -
                             std::max(t.start_s, segments[i].start_frame30 / fps);
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0 &&
        classifier.classes[static_cast<std::size_t>(predicted[static_cast<std::size_t>(best)])] ==
            t.label)
      ++counts.spans_recognised;
  }
  return counts;
}

}  // namespace labanseg
