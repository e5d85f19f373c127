// The terms of `lma`'s pair score on synthetic signals with known answers, their combination,
// and the ensemble's label agreement.
#include "labanseg/authoring/segmentation/pair_score.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace labanseg;

namespace {

// A speed profile: still (0) except a raised-cosine bump of height h on [a, b].
void add_bump(std::vector<double>& speed, int a, int b, double h) {
  for (int f = a; f <= b; ++f) {
    const double t = double(f - a) / double(b - a);
    speed[static_cast<std::size_t>(f)] += h * 0.5 * (1.0 - std::cos(2.0 * M_PI * t));
  }
}

std::vector<float> effort12(float v) { return std::vector<float>(12, v); }

// Boundary frames 0, 30, 60, 90. The Effort is 0 before 30, 1 between 30 and 90, 0 after: 30 and
// 90 are change points (C = 12), 60 is not (C = 0), 0 has no window before.
struct FourBoundaries {
  std::vector<int> frames = {0, 30, 60, 90};
  std::vector<float> before, after;
  FourBoundaries() {
    const float nan = std::nanf("");
    const float value_before[] = {nan, 0.f, 1.f, 1.f};
    const float value_after[] = {0.f, 1.f, 1.f, 0.f};
    for (int k = 0; k < 4; ++k) {
      for (float v : effort12(value_before[k])) before.push_back(v);
      for (float v : effort12(value_after[k])) after.push_back(v);
    }
  }
};

}  // namespace

TEST_CASE("pair score: depth is the log ratio of the peak to the higher boundary speed") {
  std::vector<double> speed(100, 0.0);
  add_bump(speed, 10, 50, 4.0);
  // Both boundaries still: log((4 + e) / e).
  CHECK(depth_term(speed, 10, 50) == doctest::Approx(std::log((4.0 + kSpeedEpsilon) / kSpeedEpsilon)));
  // A boundary in the middle of the motion (speed 4 at frame 30): peak / boundary = 1.
  CHECK(depth_term(speed, 30, 50) == doctest::Approx(0.0));
  // Still boundaries around no motion: 0.
  CHECK(depth_term(speed, 60, 90) == doctest::Approx(0.0));
}

TEST_CASE("pair score: single penalises a candidate that holds two motions") {
  std::vector<double> speed(120, 0.0);
  add_bump(speed, 10, 50, 4.0);
  speed[51] = 0.5;  // a short non-zero pause between the motions (a strict minimum at 50)
  add_bump(speed, 50, 90, 2.0);
  // One motion: no interior valley.
  CHECK(single_term(speed, 10, 50) == doctest::Approx(0.0));
  // Both motions: the valley at 50 falls from min(4, 2) = 2 to 0, peak 4.
  CHECK(single_term(speed, 10, 90) == doctest::Approx(-2.0 / (4.0 + kSpeedEpsilon)));
}

TEST_CASE("pair score: posture is minus the mean joint distance between the boundary frames") {
  std::vector<LimbFrame> frames(10);
  frames[7].proximal = {0.f, 0.f, 0.f};
  frames[7].middle = {0.f, 3.f, 4.f};   // 5 away
  frames[7].distal = {1.f, 0.f, 0.f};   // 1 away
  CHECK(posture_term(frames, 2, 7) == doctest::Approx(-(0.0 + 5.0 + 1.0) / 3.0));
  CHECK(posture_term(frames, 2, 3) == doctest::Approx(0.0));
}

TEST_CASE("pair score: Effort change points favour pairs that are homogeneous inside") {
  const FourBoundaries fb;
  const BoundaryEffort be{&fb.frames, &fb.before, &fb.after};
  const std::vector<double> c = effort_change_points(be);
  REQUIRE(c.size() == 4);
  CHECK(std::isnan(c[0]));
  CHECK(c[1] == doctest::Approx(12.0));
  CHECK(c[2] == doctest::Approx(0.0));
  CHECK(c[3] == doctest::Approx(12.0));

  std::vector<double> speed(100, 0.0);
  std::vector<LimbFrame> limb(100);
  const std::vector<CandidateSpan> cands = {{30, 90}, {30, 60}, {0, 60}};
  PairTermInput in;
  in.speed = &speed;
  in.frames = &limb;
  in.candidates = &cands;
  in.boundary_effort = be;
  const PairTerms t = compute_pair_terms(in);
  const std::vector<double>& change = t[static_cast<std::size_t>(PairTerm::kEffortChange)];
  CHECK(change[0] == doctest::Approx(12.0));  // change at both ends, none inside
  CHECK(change[1] == doctest::Approx(6.0));   // change at 30 only
  CHECK(change[2] == doctest::Approx(0.0 - 12.0));  // no change at its ends (0 unknown), 12 inside
  // No ensemble: its terms are 0.
  CHECK(t[static_cast<std::size_t>(PairTerm::kDeviation)][0] == 0.0);
}

TEST_CASE("pair score: a candidate that sees nothing after its end (the stream's view)") {
  // The boundaries and Effort of the case above; after-windows of W frames, the take 100 frames.
  const FourBoundaries fb;
  std::vector<double> speed(100, 0.0);
  std::vector<LimbFrame> limb(100);
  const std::vector<CandidateSpan> cands = {{30, 90}, {30, 60}, {0, 60}};
  EnsembleResult ensemble;  // every candidate's mean Effort is 1
  ensemble.deviation.assign(cands.size(), 0.f);
  ensemble.mean_outputs.assign(cands.size() * kEffortOutputCount, 1.f);
  PairTermInput in;
  in.speed = &speed;
  in.frames = &limb;
  in.candidates = &cands;
  in.ensemble = &ensemble;
  in.boundary_effort = BoundaryEffort{&fb.frames, &fb.before, &fb.after, true, 20, 99};
  const PairTerms seeing = compute_pair_terms(in);
  in.boundary_effort.sees_after_end = false;
  const PairTerms local = compute_pair_terms(in);
  const std::vector<double>& change = local[static_cast<std::size_t>(PairTerm::kEffortChange)];
  // C(b) is unknown; C(30) (window 31-50) and C(60) inside [30, 90] (61-80) end before b.
  CHECK(change[0] == doctest::Approx(12.0));         // C(30) = 12 alone, 0 inside
  CHECK(change[1] == doctest::Approx(12.0));         // C(30) alone (6 when C(60) = 0 is seen)
  CHECK(change[2] == doctest::Approx(0.0 - 12.0));   // C(0) unknown, C(30) = 12 inside
  CHECK(seeing[static_cast<std::size_t>(PairTerm::kEffortChange)][1] == doctest::Approx(6.0));
  // The contrast of [30, 60]: with E = 1 against before(30) = 0 (12) and after(60) = 1 (0).
  CHECK(seeing[static_cast<std::size_t>(PairTerm::kEffortContrast)][1] == doctest::Approx(6.0));
  CHECK(local[static_cast<std::size_t>(PairTerm::kEffortContrast)][1] == doctest::Approx(12.0));
  // With 40-frame windows, C(30)'s (31-70) ends after 60: [30, 60] knows no change point.
  in.boundary_effort.window_frames = 40;
  const PairTerms wide = compute_pair_terms(in);
  CHECK(wide[static_cast<std::size_t>(PairTerm::kEffortChange)][1] == doctest::Approx(0.0));
  CHECK(wide[static_cast<std::size_t>(PairTerm::kEffortChange)][0] == doctest::Approx(12.0));  // 31-70 ends by 90
}

TEST_CASE("pair score: combination z-scores each term and weighs it") {
  PairTerms terms;
  for (auto& v : terms) v.assign(4, 0.0);
  terms[static_cast<std::size_t>(PairTerm::kDepth)] = {1.0, 2.0, 3.0, 4.0};      // mean 2.5, sd sqrt(1.25)
  terms[static_cast<std::size_t>(PairTerm::kPosture)] = {10.0, 10.0, 10.0, 10.0};  // constant: ignored
  PairWeights w{};
  w[static_cast<std::size_t>(PairTerm::kDepth)] = 2.0;
  w[static_cast<std::size_t>(PairTerm::kPosture)] = 5.0;
  const std::vector<double> s = combine_pair_terms(terms, w);
  const double sd = std::sqrt(1.25);
  CHECK(s[0] == doctest::Approx(2.0 * (1.0 - 2.5) / sd));
  CHECK(s[3] == doctest::Approx(2.0 * (4.0 - 2.5) / sd));
  w[static_cast<std::size_t>(PairTerm::kDepth)] = 0.0;
  for (double v : combine_pair_terms(terms, w)) CHECK(v == 0.0);
}

TEST_CASE("pair score: label agreement counts classifiers naming the mean's elements") {
  // 4 classifiers. Factor 0: three pick element 2, one element 0 -> mean picks 2, agreement 3/4.
  // Factors 1-3: all pick element 1 -> agreement 1. Mean over factors = (0.75 + 3) / 4.
  std::vector<float> outputs(4 * 12, 0.f);
  for (int k = 0; k < 4; ++k) {
    float* x = &outputs[static_cast<std::size_t>(k * 12)];
    if (k < 3) x[2] = 0.9f; else x[0] = 0.9f;
    for (int f = 1; f < 4; ++f) x[3 * f + 1] = 0.8f;
  }
  std::vector<float> mean(12, 0.f);
  ensemble_deviation(Span<const float>(outputs), 4, Span<float>(mean));
  CHECK(ensemble_label_agreement(Span<const float>(outputs), 4, Span<const float>(mean)) ==
        doctest::Approx((0.75 + 3.0) / 4.0));
  CHECK(ensemble_label_agreement(Span<const float>(outputs), 0, Span<const float>(mean)) == 0.f);
}
