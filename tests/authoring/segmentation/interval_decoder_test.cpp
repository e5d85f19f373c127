// The global decoder (weighted interval scheduling) on hand-made cases with known optima,
// checked against exhaustive search on random cases.
#include "labanseg/authoring/segmentation/interval_decoder.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace labanseg;

namespace {

bool compatible(const WeightedInterval& x, const WeightedInterval& y) {
  return x.last <= y.first || y.last <= x.first;
}

double total(const std::vector<WeightedInterval>& v, const std::vector<int>& chosen) {
  double t = 0.0;
  for (int i : chosen) t += v[static_cast<std::size_t>(i)].weight;
  return t;
}

// The best total by trying every subset (small n only).
double brute_force(const std::vector<WeightedInterval>& v) {
  const std::size_t n = v.size();
  double best = 0.0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    double sum = 0.0;
    bool ok = true;
    for (std::size_t i = 0; i < n && ok; ++i) {
      if (!(mask & (1u << i))) continue;
      if (v[i].weight <= 0.0) ok = false;
      for (std::size_t j = i + 1; j < n && ok; ++j) {
        if ((mask & (1u << j)) && !compatible(v[i], v[j])) ok = false;
      }
      sum += v[i].weight;
    }
    if (ok) best = std::max(best, sum);
  }
  return best;
}

// n intervals starting in frames 0-200, 1-80 frames long, weights in [-1, 4).
std::vector<WeightedInterval> random_intervals(std::mt19937& rng, int n) {
  std::uniform_int_distribution<int> start(0, 200), length(1, 80);
  std::uniform_real_distribution<double> weight(-1.0, 4.0);
  std::vector<WeightedInterval> v(static_cast<std::size_t>(n));
  for (WeightedInterval& w : v) {
    w.first = start(rng);
    w.last = w.first + length(rng);
    w.weight = weight(rng);
  }
  return v;
}

}  // namespace

TEST_CASE("interval decoder: one long interval against two short ones it covers") {
  // [0,100] weighs 5; [0,40] + [40,100] (sharing frame 40) weigh 3 + 3 = 6: the pair wins.
  std::vector<WeightedInterval> v = {{0, 100, 5.0}, {0, 40, 3.0}, {40, 100, 3.0}};
  CHECK(best_interval_set(v) == std::vector<int>{1, 2});
  // Lighter pair: the long one wins.
  v[2].weight = 1.5;
  CHECK(best_interval_set(v) == std::vector<int>{0});
}

TEST_CASE("interval decoder: greedy by weight is not optimal, the programme is") {
  // The heaviest interval [10,60] (w 4) blocks [0,30] (3) and [30,80] (3): optimum is 6 with
  // [0,30],[30,80] plus [80,120] (2) = 8; greedy-by-weight would take 4 + 2 = 6.
  const std::vector<WeightedInterval> v = {{10, 60, 4.0}, {0, 30, 3.0}, {30, 80, 3.0}, {80, 120, 2.0}};
  const std::vector<int> chosen = best_interval_set(v);
  CHECK(chosen == std::vector<int>{1, 2, 3});
  CHECK(total(v, chosen) == doctest::Approx(8.0));
}

TEST_CASE("interval decoder: non-positive, inverted and non-finite intervals are never chosen") {
  const std::vector<WeightedInterval> v = {
      {0, 20, -1.0}, {30, 50, 0.0}, {60, 40, 9.0}, {70, 90, std::nan("")}, {100, 130, 0.5}};
  CHECK(best_interval_set(v) == std::vector<int>{4});
  CHECK(best_interval_set({}).empty());
  CHECK(best_interval_set({{0, 10, -2.0}}).empty());
}

TEST_CASE("interval decoder: overlap by one frame more than a shared boundary is refused") {
  // [0,40] and [39,80] overlap on frames 39-40: only one can be taken.
  const std::vector<WeightedInterval> v = {{0, 40, 2.0}, {39, 80, 2.5}};
  CHECK(best_interval_set(v) == std::vector<int>{1});
}

TEST_CASE("interval decoder: matches exhaustive search on random cases") {
  std::mt19937 rng(7);
  for (int round = 0; round < 200; ++round) {
    const std::vector<WeightedInterval> v = random_intervals(rng, 1 + round % 12);
    const std::vector<int> chosen = best_interval_set(v);
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      for (std::size_t j = i + 1; j < chosen.size(); ++j) {
        REQUIRE(compatible(v[static_cast<std::size_t>(chosen[i])], v[static_cast<std::size_t>(chosen[j])]));
      }
    }
    REQUIRE(total(v, chosen) == doctest::Approx(brute_force(v)));
  }
}

TEST_CASE("interval decoder: committing as the stream does keeps what it committed") {
  // [0,40] and [40,100] weigh 3 + 3; [0,100] weighs 7 and wins over the whole take.
  const std::vector<WeightedInterval> v = {{0, 40, 3.0}, {40, 100, 3.0}, {0, 100, 7.0}};
  CHECK(best_interval_set(v) == std::vector<int>{2});
  // Committing 0 frames behind: at frame 40 the best set is [0,40], committed; [0,100] would
  // start before it ends, so the pair stays.
  CHECK(best_interval_set(v, 0) == std::vector<int>{0, 1});
  // [0,40] is committed at frame 40 + D unless [0,100] is in by then (frame 100): D = 59 still
  // commits it, D = 60 waits long enough for the whole take's choice.
  CHECK(best_interval_set(v, 59) == std::vector<int>{0, 1});
  CHECK(best_interval_set(v, 60) == std::vector<int>{2});
}

TEST_CASE("interval decoder: committed sets are compatible, never better than the optimum, the optimum with a long delay") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> delay(0, 40);
  for (int round = 0; round < 200; ++round) {
    const std::vector<WeightedInterval> v = random_intervals(rng, 1 + round % 12);
    const std::vector<int> committed = best_interval_set(v, delay(rng));
    for (std::size_t i = 0; i < committed.size(); ++i) {
      if (i > 0) REQUIRE(v[static_cast<std::size_t>(committed[i - 1])].last <= v[static_cast<std::size_t>(committed[i])].first);
    }
    REQUIRE(total(v, committed) <= brute_force(v) + 1e-9);
    // A delay longer than the take: nothing is committed before every interval is in.
    REQUIRE(best_interval_set(v, 400) == best_interval_set(v));
  }
}
