// Grouping items (segments, behaviours) into types from their pairwise distances, the number of
// types chosen from the data: average-linkage agglomerative clustering, cut where the silhouette
// (Rousseeuw 1987) is largest, or one type when no cut separates the items well; or, given a
// distance scale, cut where the closest clusters lie farther apart than it.
#pragma once

#include <vector>

namespace labanseg {

struct TypeClusteringOptions {
  int max_types = 12;
  // The best cut's mean silhouette must reach this, else every item is one type (a take of
  // eight kicks has one motion type, not two that split its kicks).
  double min_silhouette = 0.25;
  // When > 0: merging stops at the first pair of clusters whose linkage reaches this distance
  // (a scale the caller knows, such as how far two halves of one item lie apart), instead of
  // the silhouette's cut.
  double merge_below = 0.0;
};

struct TypeClustering {
  std::vector<int> type;          // per item, 0-based, numbered by each type's first item
  std::vector<int> medoid;        // per type: the item whose summed distance to its type is least
  std::vector<double> similarity;  // per item in [0, 1]: exp(-distance to its medoid / median distance)
  double silhouette = 0.0;         // of the chosen cut (0 for one type)
  int types() const { return static_cast<int>(medoid.size()); }
};

// `distance`: n x n, symmetric, row-major, zero diagonal, finite. n = 0 gives no types; n < 3
// gives one type (under the silhouette's cut).
TypeClustering cluster_types(const std::vector<double>& distance, int n, const TypeClusteringOptions& options = {});

}  // namespace labanseg
