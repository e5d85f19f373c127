#include "labanseg/authoring/segmentation/type_clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labanseg {
namespace {

// Mean silhouette of `labels` (k >= 2 clusters): per item (b - a) / max(a, b), a its mean
// distance to its own cluster, b the least mean distance to another; 0 for a singleton.
double mean_silhouette(const std::vector<double>& d, int n, const std::vector<int>& labels, int k) {
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> sum(static_cast<std::size_t>(k), 0.0);
    std::vector<int> count(static_cast<std::size_t>(k), 0);
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      sum[static_cast<std::size_t>(labels[static_cast<std::size_t>(j)])] += d[static_cast<std::size_t>(i * n + j)];
      ++count[static_cast<std::size_t>(labels[static_cast<std::size_t>(j)])];
    }
    const int own = labels[static_cast<std::size_t>(i)];
    if (count[static_cast<std::size_t>(own)] == 0) continue;  // singleton: 0
    const double a = sum[static_cast<std::size_t>(own)] / count[static_cast<std::size_t>(own)];
    double b = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c) {
      if (c != own && count[static_cast<std::size_t>(c)] > 0) {
        b = std::min(b, sum[static_cast<std::size_t>(c)] / count[static_cast<std::size_t>(c)]);
      }
    }
    const double m = std::max(a, b);
    if (std::isfinite(b) && m > 0.0) total += (b - a) / m;
  }
  return total / n;
}

// Labels renumbered 0.. in order of each cluster's first item.
std::vector<int> renumbered(const std::vector<int>& labels) {
  std::vector<int> map, out;
  for (int l : labels) {
    if (l >= static_cast<int>(map.size())) map.resize(static_cast<std::size_t>(l) + 1, -1);
    int& m = map[static_cast<std::size_t>(l)];
    if (m < 0) m = *std::max_element(map.begin(), map.end()) + 1;
    out.push_back(m);
  }
  return out;
}

double average_linkage(const std::vector<double>& d, int n, const std::vector<int>& a, const std::vector<int>& b) {
  double sum = 0.0;
  for (int i : a) {
    for (int j : b) sum += d[static_cast<std::size_t>(i * n + j)];
  }
  return sum / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

// The closest pair of clusters (average linkage) and their distance.
double closest_pair(const std::vector<double>& d, int n, const std::vector<std::vector<int>>& clusters,
                    std::size_t& p, std::size_t& q) {
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < clusters.size(); ++a) {
    for (std::size_t b = a + 1; b < clusters.size(); ++b) {
      const double l = average_linkage(d, n, clusters[a], clusters[b]);
      if (l < closest) closest = l, p = a, q = b;
    }
  }
  return closest;
}

std::vector<int> labels_of(const std::vector<std::vector<int>>& clusters, int n) {
  std::vector<int> labels(static_cast<std::size_t>(n));
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c]) labels[static_cast<std::size_t>(i)] = static_cast<int>(c);
  }
  return labels;
}

// Merges the closest clusters while they lie closer than `below`.
std::vector<int> threshold_cut(const std::vector<double>& d, int n, double below) {
  std::vector<std::vector<int>> clusters;
  for (int i = 0; i < n; ++i) clusters.push_back({i});
  while (clusters.size() > 1) {
    std::size_t p = 0, q = 1;
    if (closest_pair(d, n, clusters, p, q) >= below) break;
    clusters[p].insert(clusters[p].end(), clusters[q].begin(), clusters[q].end());
    clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(q));
  }
  return labels_of(clusters, n);
}

}  // namespace

TypeClustering cluster_types(const std::vector<double>& d, int n, const TypeClusteringOptions& options) {
  TypeClustering out;
  if (n <= 0) return out;
  std::vector<int> best(static_cast<std::size_t>(n), 0);
  if (options.merge_below > 0.0) {
    best = threshold_cut(d, n, options.merge_below);
  } else if (n >= 3) {
    // Average linkage: clusters as item lists, merged closest pair first; every cut from n - 1
    // clusters down to 2 is scored.
    std::vector<std::vector<int>> clusters;
    for (int i = 0; i < n; ++i) clusters.push_back({i});
    double best_score = -1.0;
    while (clusters.size() > 2) {
      std::size_t p = 0, q = 1;
      closest_pair(d, n, clusters, p, q);
      clusters[p].insert(clusters[p].end(), clusters[q].begin(), clusters[q].end());
      clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(q));
      const int k = static_cast<int>(clusters.size());
      if (k > options.max_types) continue;
      const std::vector<int> labels = labels_of(clusters, n);
      const double score = mean_silhouette(d, n, labels, k);
      if (score > best_score) best_score = score, best = labels;
    }
    if (best_score < options.min_silhouette) {
      best.assign(static_cast<std::size_t>(n), 0);
      best_score = 0.0;
    }
    out.silhouette = best_score;
  }
  out.type = renumbered(best);
  const int k = *std::max_element(out.type.begin(), out.type.end()) + 1;
  std::vector<double> all;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) all.push_back(d[static_cast<std::size_t>(i * n + j)]);
  }
  double median = 1.0;
  if (!all.empty()) {
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2), all.end());
    median = std::max(all[all.size() / 2], 1e-12);
  }
  out.medoid.assign(static_cast<std::size_t>(k), -1);
  std::vector<double> least(static_cast<std::size_t>(k), std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    const int t = out.type[static_cast<std::size_t>(i)];
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      if (out.type[static_cast<std::size_t>(j)] == t) sum += d[static_cast<std::size_t>(i * n + j)];
    }
    if (sum < least[static_cast<std::size_t>(t)]) least[static_cast<std::size_t>(t)] = sum, out.medoid[static_cast<std::size_t>(t)] = i;
  }
  for (int i = 0; i < n; ++i) {
    const int m = out.medoid[static_cast<std::size_t>(out.type[static_cast<std::size_t>(i)])];
    out.similarity.push_back(std::exp(-d[static_cast<std::size_t>(i * n + m)] / median));
  }
  return out;
}

}  // namespace labanseg
