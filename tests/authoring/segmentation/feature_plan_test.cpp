// The fast paths of the segmentation search against the plain ones on real data (CMU 86_01's
// right arm and the default model): FeaturePlan/evaluate_plan() against evaluate_selected() and
// evaluate(), and the blocked shift ensemble against Eq. 1-2 evaluated classifier by classifier
// with EffortModel::evaluate(); results independent of threads and block size.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/runtime/feature_bank.h"
#include "labanseg/runtime/shift_ensemble.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::vector<LimbFrame> arm_86_01() {
  const Take take = load_take(test::data_path("cmu86/86_01.amc"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  return limb_frames(tracks, Limb::kRightArm);
}

// The first 700 frames of 86_01's right arm, the shipped Effort model and the track's bank.
struct ArmTrack {
  std::vector<LimbFrame> frames;
  EffortModel model;
  FeatureBank bank;
};
std::unique_ptr<ArmTrack> arm_track_700() {
  auto t = std::make_unique<ArmTrack>();
  t->frames = arm_86_01();
  t->frames.resize(700);
  t->model = read_effort_model_file(test::source_path("assets/models/effort.lsm"));
  REQUIRE(t->bank.prepare(Span<const LimbFrame>(t->frames.data(), t->frames.size()), t->model.max_shift()) ==
          Status::kOk);
  return t;
}

// Candidate segments 20-100 frames long between any two of `boundaries`.
std::vector<CandidateSpan> boundary_pairs(const std::vector<int>& boundaries) {
  std::vector<CandidateSpan> out;
  for (std::size_t i = 0; i < boundaries.size(); ++i) {
    for (std::size_t j = i + 1; j < boundaries.size(); ++j) {
      const int length = boundaries[j] - boundaries[i] + 1;
      if (length >= 20 && length <= 100) out.push_back({boundaries[i], boundaries[j]});
    }
  }
  return out;
}

// Two candidate sets sharing most of their boundaries, as when the pruned search's speed
// threshold moves: B drops every fifth boundary of A and adds a few of its own (700 frames).
void two_candidate_sets(std::vector<CandidateSpan>& set_a, std::vector<CandidateSpan>& set_b) {
  std::vector<int> a_frames, b_frames;
  for (int f = 10; f < 690; f += 23) a_frames.push_back(f);
  for (std::size_t i = 0; i < a_frames.size(); ++i) {
    if (i % 5 != 4) b_frames.push_back(a_frames[i]);
  }
  for (int f : {131, 402, 577}) b_frames.push_back(f);
  std::sort(b_frames.begin(), b_frames.end());
  set_a = boundary_pairs(a_frames);
  set_b = boundary_pairs(b_frames);
}

bool close(float a, float b, float relative) {
  return std::fabs(a - b) <= relative * std::max(1.f, std::max(std::fabs(a), std::fabs(b)));
}

}  // namespace

TEST_CASE("evaluate_plan equals evaluate_selected and evaluate on 86_01") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::vector<LimbFrame> frames = arm_86_01();
  const EffortModel model = read_effort_model_file(test::source_path("assets/models/effort.lsm"));
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(frames.data(), frames.size()), 5) == Status::kOk);
  const int n = bank.frame_count();
  REQUIRE(n > 1000);

  // Feature lists: the model's inputs, every feature, an unordered subset with repeats.
  std::vector<std::vector<int>> lists;
  lists.emplace_back(model.input_features().begin(), model.input_features().end());
  lists.emplace_back(static_cast<std::size_t>(FeatureBank::feature_count()));
  for (int i = 0; i < FeatureBank::feature_count(); ++i) lists.back()[static_cast<std::size_t>(i)] = i;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> any(0, FeatureBank::feature_count() - 1);
  lists.emplace_back();
  for (int i = 0; i < 500; ++i) lists.back().push_back(any(rng));
  lists.back().push_back(lists.back().front());

  // Ranges: short and long, at the padded ends and inside, the 11 x 11 grid of one candidate.
  std::vector<std::pair<int, int>> ranges = {{-5, -4}, {-5, 30}, {0, 1}, {n - 2, n + 4}, {n - 120, n - 1}};
  std::uniform_int_distribution<int> start(-5, n - 130), length(1, 125);
  for (int k = 0; k < 150; ++k) {
    const int f = start(rng);
    ranges.push_back({f, f + length(rng)});
  }
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) ranges.push_back({400 + i, 460 + j});
  }

  std::vector<float> all(static_cast<std::size_t>(FeatureBank::feature_count()));
  int compared = 0, exact = 0, within = 0;
  for (const std::vector<int>& list : lists) {
    FeaturePlan plan;
    REQUIRE(plan.build(Span<const int>(list.data(), list.size())) == Status::kOk);
    REQUIRE(plan.size() == list.size());
    std::vector<float> fast(list.size()), plain(list.size());
    for (const auto& r : ranges) {
      REQUIRE(bank.evaluate_plan(r.first, r.second, plan, Span<float>(fast)) == Status::kOk);
      REQUIRE(bank.evaluate_selected(r.first, r.second, Span<const int>(list.data(), list.size()),
                                     Span<float>(plain)) == Status::kOk);
      REQUIRE(bank.evaluate(r.first, r.second, Span<float>(all)) == Status::kOk);
      for (std::size_t k = 0; k < list.size(); ++k) {
        ++compared;
        REQUIRE(std::isfinite(fast[k]));
        exact += fast[k] == plain[k] ? 1 : 0;
        const float reference = all[static_cast<std::size_t>(list[k])];
        within += close(fast[k], reference, 1e-5f) && close(fast[k], plain[k], 1e-5f) ? 1 : 0;
      }
    }
  }
  MESSAGE(compared << " values: " << exact << " bitwise equal to evaluate_selected, " << within
                   << " within 1e-5 relative of evaluate and evaluate_selected");
  CHECK(within == compared);
  CHECK(exact == compared);  // the same arithmetic, grouped

  // Failure modes: a bad index, a wrong-sized output, a range beyond the padding.
  FeaturePlan plan;
  const std::vector<int> bad = {3, FeatureBank::feature_count()};
  CHECK(plan.build(Span<const int>(bad.data(), bad.size())) == Status::kInvalidArgument);
  CHECK(plan.size() == 0);
  const std::vector<int> good = {3, 4};
  REQUIRE(plan.build(Span<const int>(good.data(), good.size())) == Status::kOk);
  std::vector<float> one(1), two(2);
  CHECK(bank.evaluate_plan(0, 10, plan, Span<float>(one)) == Status::kInvalidArgument);
  CHECK(bank.evaluate_plan(-6, 10, plan, Span<float>(two)) == Status::kInvalidArgument);
  CHECK(bank.evaluate_plan(3, 3, plan, Span<float>(two)) == Status::kInvalidArgument);
}

TEST_CASE("the blocked shift ensemble equals Eq. 1-2 classifier by classifier on 86_01") {
  LABANSEG_REQUIRE_SHARED_DATA();
  std::vector<LimbFrame> frames = arm_86_01();
  frames.resize(900);
  const EffortModel model = read_effort_model_file(test::source_path("assets/models/effort.lsm"));
  const int s = model.max_shift();
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(frames.data(), frames.size()), s) == Status::kOk);
  std::vector<CandidateSpan> candidates;
  for (int a = 0; a + 20 <= 900; a += 37) {
    for (int len = 20; len <= 100 && a + len <= 900; len += 9) candidates.push_back({a, a + len - 1});
  }
  candidates.push_back({300, 319});
  candidates.push_back({301, 319});  // overlapping ranges with the previous one
  const Span<const CandidateSpan> span(candidates.data(), candidates.size());

  EnsembleOptions options;
  options.standardization = EnsembleStandardization::kCandidates;
  EnsembleResult result;
  REQUIRE(evaluate_shift_ensemble(model, bank, span, options, result) == Status::kOk);
  // Independent of threads and block size, bit for bit.
  for (const auto& [threads, chunk] : std::vector<std::pair<int, int>>{{2, 1024}, {1, 1}, {2, 7}, {3, 64}}) {
    EnsembleOptions other = options;
    other.threads = threads;
    other.chunk_candidates = chunk;
    EnsembleResult r;
    REQUIRE(evaluate_shift_ensemble(model, bank, span, other, r) == Status::kOk);
    CHECK(r.deviation == result.deviation);
    CHECK(r.mean_outputs == result.mean_outputs);
    CHECK(r.unshifted == result.unshifted);
    CHECK(r.label_agreement == result.label_agreement);
  }

  // The reference: every classifier on its own range, evaluate_selected + EffortModel::evaluate.
  EffortStandardizer z;
  REQUIRE(candidate_standardizer(model, bank, span, z) == Status::kOk);
  std::vector<int> idx(model.input_features().begin(), model.input_features().end());
  std::vector<float> x(idx.size()), out12(12), scratch(model.scratch_size(1));
  float worst = 0.f;
  for (std::size_t c = 0; c < candidates.size(); c += 5) {
    std::vector<float> outputs;
    for (int i = -s; i <= s; ++i) {
      for (int j = -s; j <= s; ++j) {
        REQUIRE(bank.evaluate_selected(candidates[c].first + i, candidates[c].last + j,
                                       Span<const int>(idx.data(), idx.size()), Span<float>(x)) == Status::kOk);
        REQUIRE(z.apply(Span<float>(x), 1) == Status::kOk);
        REQUIRE(model.evaluate(effort_shift_index(i, j, s), Span<const float>(x), Span<float>(out12),
                               Span<float>(scratch)) == Status::kOk);
        outputs.insert(outputs.end(), out12.begin(), out12.end());
        if (i == 0 && j == 0) {
          for (int e = 0; e < 12; ++e) {
            const float got = result.unshifted[c * 12 + static_cast<std::size_t>(e)];
            worst = std::max(worst, std::fabs(got - out12[static_cast<std::size_t>(e)]));
          }
        }
      }
    }
    std::vector<float> mean(12);
    const float d = ensemble_deviation(Span<const float>(outputs), model.shift_count(), Span<float>(mean));
    CHECK(close(result.deviation[c], d, 1e-5f));
    for (int e = 0; e < 12; ++e) {
      CHECK(close(result.mean_outputs[c * 12 + static_cast<std::size_t>(e)], mean[static_cast<std::size_t>(e)], 1e-5f));
    }
  }
  MESSAGE("largest difference of an unshifted output from EffortModel::evaluate: " << worst);
  CHECK(worst <= 1e-5f);
}

TEST_CASE("a range-feature cache changes no result, across candidate sets, evictions and tracks") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::unique_ptr<ArmTrack> arm = arm_track_700();
  const std::vector<LimbFrame>& frames = arm->frames;
  const EffortModel& model = arm->model;
  const int s = model.max_shift();
  const FeatureBank& bank = arm->bank;
  std::vector<CandidateSpan> set_a, set_b;
  two_candidate_sets(set_a, set_b);
  REQUIRE(set_a.size() > 40);
  REQUIRE(set_b.size() > 40);

  auto run = [&](const std::vector<CandidateSpan>& set, RangeFeatureCache* cache, int threads) {
    EnsembleOptions options;
    options.threads = threads;
    options.cache = cache;
    EnsembleResult r;
    REQUIRE(evaluate_shift_ensemble(model, bank, Span<const CandidateSpan>(set.data(), set.size()), options, r) ==
            Status::kOk);
    return r;
  };
  auto same = [](const EnsembleResult& x, const EnsembleResult& y) {
    CHECK(x.deviation == y.deviation);
    CHECK(x.mean_outputs == y.mean_outputs);
    CHECK(x.unshifted == y.unshifted);
    CHECK(x.label_agreement == y.label_agreement);
  };
  const EnsembleResult plain_a = run(set_a, nullptr, 2), plain_b = run(set_b, nullptr, 2);

  RangeFeatureCache cache;
  same(run(set_a, &cache, 2), plain_a);  // fills it
  const std::size_t after_a = cache.ranges();
  CHECK(after_a > set_a.size() * 60);  // most of each candidate's 121 ranges are distinct
  same(run(set_b, &cache, 2), plain_b);  // mostly answered from it
  const std::size_t added = cache.ranges() - after_a;
  MESSAGE("ranges kept after set A: " << after_a << "; set B added " << added << " (" << set_b.size()
                                      << " candidates, " << cache.bytes() / (1 << 20) << " MiB)");
  CHECK(added < after_a / 2);
  same(run(set_a, &cache, 1), plain_a);  // back again, one thread

  // A cache far smaller than one set: the oldest blocks go, the numbers stay.
  RangeFeatureCache small(std::size_t{4} << 20);
  same(run(set_a, &small, 2), plain_a);
  same(run(set_b, &small, 2), plain_b);
  CHECK(small.bytes() <= std::size_t{8} << 20);  // one block (1,024 rows) may stay above the budget

  // Another track's bank through the same cache: it starts over rather than answer from it.
  std::vector<LimbFrame> other(frames.begin() + 50, frames.end());
  FeatureBank other_bank;
  REQUIRE(other_bank.prepare(Span<const LimbFrame>(other.data(), other.size()), s) == Status::kOk);
  EnsembleOptions options;
  EnsembleResult plain_other, cached_other;
  options.threads = 2;
  REQUIRE(evaluate_shift_ensemble(model, other_bank, Span<const CandidateSpan>(set_a.data(), 40), options,
                                  plain_other) == Status::kOk);
  options.cache = &cache;
  REQUIRE(evaluate_shift_ensemble(model, other_bank, Span<const CandidateSpan>(set_a.data(), 40), options,
                                  cached_other) == Status::kOk);
  same(cached_other, plain_other);
  CHECK(cache.ranges() < after_a);  // emptied, then holds the new track's ranges only
}

TEST_CASE("fill_range_cache warms a cache: the ensemble then computes no range, and every number stays") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::unique_ptr<ArmTrack> arm = arm_track_700();
  const EffortModel& model = arm->model;
  const FeatureBank& bank = arm->bank;
  std::vector<CandidateSpan> set_a, set_b;
  two_candidate_sets(set_a, set_b);
  std::vector<CandidateSpan> both = set_a;  // what a slider step up reaches: a superset of both
  both.insert(both.end(), set_b.begin(), set_b.end());
  auto span = [](const std::vector<CandidateSpan>& v) { return Span<const CandidateSpan>(v.data(), v.size()); };

  RangeFeatureCache cache;
  std::size_t computed = 0;
  REQUIRE(fill_range_cache(model, bank, span(both), 2, cache, nullptr, &computed) == Status::kOk);
  const std::size_t kept = cache.ranges();
  MESSAGE("warmed " << kept << " ranges (" << computed << " computed) for " << both.size() << " candidates");
  CHECK(kept > set_a.size() * 60);
  CHECK(computed == kept);  // each distinct range once
  REQUIRE(fill_range_cache(model, bank, span(set_b), 1, cache, nullptr, &computed) == Status::kOk);
  CHECK(computed == 0);  // all there already

  EnsembleOptions options;
  options.threads = 2;
  EnsembleResult plain, warmed;
  REQUIRE(evaluate_shift_ensemble(model, bank, span(set_b), options, plain) == Status::kOk);
  options.cache = &cache;
  REQUIRE(evaluate_shift_ensemble(model, bank, span(set_b), options, warmed) == Status::kOk);
  CHECK(cache.ranges() == kept);  // the ensemble found every row: it computed (and added) none
  CHECK(warmed.deviation == plain.deviation);
  CHECK(warmed.mean_outputs == plain.mean_outputs);
  CHECK(warmed.label_agreement == plain.label_agreement);

  // A budget smaller than the candidates' rows: it stops short of it and drops nothing.
  RangeFeatureCache small(std::size_t{16} << 20);
  REQUIRE(fill_range_cache(model, bank, span(both), 2, small) == Status::kOk);
  CHECK(small.ranges() > 0);
  CHECK(small.ranges() < kept);
  CHECK(small.bytes() <= std::size_t{16} << 20);

  // Candidates longer than the cache's direct table (256 frames): kept in its map, same numbers.
  const std::vector<CandidateSpan> long_ones = {{40, 400}, {45, 420}, {300, 640}};
  RangeFeatureCache long_cache;
  REQUIRE(fill_range_cache(model, bank, span(long_ones), 2, long_cache, nullptr, &computed) == Status::kOk);
  CHECK(computed == long_cache.ranges());
  CHECK(computed > 300);
  options.cache = nullptr;
  REQUIRE(evaluate_shift_ensemble(model, bank, span(long_ones), options, plain) == Status::kOk);
  options.cache = &long_cache;
  REQUIRE(evaluate_shift_ensemble(model, bank, span(long_ones), options, warmed) == Status::kOk);
  CHECK(long_cache.ranges() == computed);  // found every row
  CHECK(warmed.mean_outputs == plain.mean_outputs);
  CHECK(warmed.deviation == plain.deviation);

  // Cancelled before it starts: nothing computed, not an error.
  const std::atomic<bool> cancel{true};
  RangeFeatureCache untouched;
  REQUIRE(fill_range_cache(model, bank, span(both), 2, untouched, &cancel, &computed) == Status::kOk);
  CHECK(computed == 0);
  CHECK(untouched.ranges() == 0);

  // A candidate whose shifted ranges would leave the padded track: refused, as by the ensemble.
  const std::vector<CandidateSpan> outside = {{-20, 40}};
  CHECK(fill_range_cache(model, bank, span(outside), 1, untouched) == Status::kInvalidArgument);
  const std::vector<CandidateSpan> too_short = {{100, 105}};
  CHECK(fill_range_cache(model, bank, span(too_short), 1, untouched) == Status::kInvalidArgument);
}

TEST_CASE("the ensemble and the limb analysis stop when cancelled, and keep nothing half done") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::unique_ptr<ArmTrack> arm = arm_track_700();
  const std::vector<LimbFrame>& frames = arm->frames;
  const EffortModel& model = arm->model;
  const FeatureBank& bank = arm->bank;
  std::vector<CandidateSpan> set_a, set_b;
  two_candidate_sets(set_a, set_b);
  const std::atomic<bool> cancel{true};
  RangeFeatureCache cache;
  EnsembleOptions options;
  options.threads = 2;
  options.cache = &cache;
  options.cancel = &cancel;
  EnsembleResult r;
  CHECK(evaluate_shift_ensemble(model, bank, Span<const CandidateSpan>(set_a.data(), set_a.size()), options, r) ==
        Status::kCancelled);
  CHECK(cache.ranges() == 0);
  CHECK(std::string(status_message(Status::kCancelled)) == "cancelled");

  // The analysis throws LmaCancelled; one without the flag then is the plain one.
  LmaOptions lma;
  lma.threads = 2;
  lma.effort_window_frames = 20;
  lma.feature_cache = &cache;
  lma.cancel = &cancel;
  CHECK_THROWS_AS(analyse_limb_lma(model, frames, Limb::kRightArm, lma), LmaCancelled);
  lma.cancel = nullptr;
  const LmaLimbAnalysis cached = analyse_limb_lma(model, frames, Limb::kRightArm, lma);
  lma.feature_cache = nullptr;
  const LmaLimbAnalysis plain = analyse_limb_lma(model, frames, Limb::kRightArm, lma);
  CHECK(cached.segments.size() == plain.segments.size());
  CHECK(cached.ensemble.deviation == plain.ensemble.deviation);
  auto same_or_both_nan = [](const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    }
    return true;
  };
  CHECK(!cached.boundary_after.empty());
  CHECK(same_or_both_nan(cached.boundary_after, plain.boundary_after));  // NaN where a window is too short
}
