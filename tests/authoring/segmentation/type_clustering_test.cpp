// Types from distances (type_clustering.h): well separated groups come out as groups, one
// tight group stays one type, a distance scale cuts where the silhouette would not, and the
// similarity to a type's medoid is 1 at the medoid.
#include "labanseg/authoring/segmentation/type_clustering.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace labanseg;

namespace {

// Distances between points on a line.
std::vector<double> line_distances(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> d(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d[static_cast<std::size_t>(i * n + j)] = std::abs(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]);
  }
  return d;
}

}  // namespace

TEST_CASE("type clustering: three separated groups, numbered by first appearance") {
  const std::vector<double> x = {10.0, 0.0, 10.2, 0.1, 20.0, 9.9, 0.2, 20.1};
  const TypeClustering c = cluster_types(line_distances(x), static_cast<int>(x.size()));
  CHECK(c.types() == 3);
  CHECK(c.type == std::vector<int>{0, 1, 0, 1, 2, 0, 1, 2});
  CHECK(c.silhouette > 0.9);
  for (int t = 0; t < c.types(); ++t) {
    CHECK(c.type[static_cast<std::size_t>(c.medoid[static_cast<std::size_t>(t)])] == t);
    CHECK(c.similarity[static_cast<std::size_t>(c.medoid[static_cast<std::size_t>(t)])] == doctest::Approx(1.0));
  }
  for (double s : c.similarity) CHECK((s > 0.0 && s <= 1.0));
}

TEST_CASE("type clustering: items equally far apart are one type; a scale decides instead of the silhouette") {
  // All equally far apart (a simplex): no cut separates them (silhouette 0, below the minimum).
  std::vector<double> simplex(64, 1.0);
  for (int i = 0; i < 8; ++i) simplex[static_cast<std::size_t>(i * 9)] = 0.0;
  const TypeClustering one = cluster_types(simplex, 8);
  CHECK(one.types() == 1);
  CHECK(one.silhouette == 0.0);
  // Two groups 3 apart: the silhouette splits them; a scale of 5 keeps them one type, 2 splits.
  const std::vector<double> two = {0.0, 0.5, 1.0, 4.0, 4.5, 5.0};
  CHECK(cluster_types(line_distances(two), 6).types() == 2);
  TypeClusteringOptions wide;
  wide.merge_below = 5.0;
  CHECK(cluster_types(line_distances(two), 6, wide).types() == 1);
  TypeClusteringOptions narrow;
  narrow.merge_below = 2.0;
  CHECK(cluster_types(line_distances(two), 6, narrow).types() == 2);
  // With a scale, even two items can be two types.
  CHECK(cluster_types(line_distances({0.0, 9.0}), 2, narrow).types() == 2);
  CHECK(cluster_types(line_distances({0.0, 9.0}), 2).types() == 1);
  CHECK(cluster_types({}, 0).types() == 0);
}
