// Pair-score weights learned from truth (pair_weight_learning.h) on real takes: on CMU 86_01 and
// the synthetic sample, the learned weights rank the candidate pairs that match a truth span
// above the others (in-sample pair AUC) at least as well as the hand-chosen defaults; a masked
// term gets weight 0; a source whose pairs are all of one class teaches nothing.
#include <doctest/doctest.h>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/evaluation/pair_auc.h"
#include "labanseg/authoring/evaluation/pair_weight_learning.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// In-sample AUC of score = sum of w z over the eligible pairs of `source`.
double auc_with(const LoadedSource& source, const MethodParams& params, const PairWeights& w,
                const MethodContext& context) {
  std::vector<double> scores;
  std::vector<std::uint8_t> positive;
  for (const EvalTake& t : source.takes) {
    const SegmentationInput input{&t.take, &t.tracks, context.effort_model, context.threads, true};
    for (const PairSample& p : lma_pair_samples(input, params)) {
      if (!p.eligible) continue;
      double s = 0.0;
      for (std::size_t k = 0; k < w.size(); ++k) s += w[k] * p.z[k];
      const TimeSpan span{p.start_frame30 / t.tracks.fps, p.end_frame30 / t.tracks.fps};
      std::vector<TimeSpan> truth;
      for (const TruthSpan& m : t.truth) truth.push_back({m.start_s, m.end_s});
      const bool hit = matches_any(truth, span, 0.5);
      scores.push_back(s);
      positive.push_back(hit ? 1 : 0);
    }
  }
  return roc_auc(scores, positive);
}

}  // namespace

TEST_CASE("pair weight learning: learned weights rank matching pairs at least as well as the defaults") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const EffortModel model = read_effort_model_file(test::source_path("assets/models/effort.lsm"));
  MethodContext context;
  context.effort_model = &model;
  context.threads = 2;
  std::vector<LoadedSource> sources(2);
  sources[0].name = "cmu86";
  sources[0].takes.push_back(
      load_eval_take(test::data_path("cmu86/86_01.amc"), test::data_path("cmu86/86_01.motions.csv")));
  sources[1].name = "synthetic";
  sources[1].takes.push_back(load_eval_take(test::source_path("assets/takes/sample.bvh"),
                                            test::source_path("assets/takes/sample.truth.csv")));
  const auto method = make_method("lma");
  MethodParams params = resolve_params(*method, {});
  params["w_length"] = 0.0;
  PairTermMask use;
  use.fill(true);
  use[static_cast<std::size_t>(PairTerm::kLength)] = false;
  const LearnedPairWeights learned = learn_pair_weights(sources, params, use, 0.5, context);
  CHECK(learned.samples > 100);
  CHECK(learned.positives > 10);
  CHECK(learned.weights[static_cast<std::size_t>(PairTerm::kLength)] == 0.0);
  PairWeights defaults{};
  for (int t = 0; t < kPairTermCount; ++t) {
    defaults[static_cast<std::size_t>(t)] = params.at(std::string("w_") + pair_term_name(static_cast<PairTerm>(t)));
  }
  for (const LoadedSource& s : sources) {
    CAPTURE(s.name);
    const double learned_auc = auc_with(s, params, learned.weights, context);
    const double default_auc = auc_with(s, params, defaults, context);
    MESSAGE(s.name << ": in-sample pair AUC learned " << learned_auc << ", defaults " << default_auc);
    CHECK(learned_auc > 0.6);
    CHECK(learned_auc >= default_auc - 0.02);  // fitted to this very data: never clearly worse
  }

  // One class only (a truth span nothing matches): nothing to learn, every weight 0.
  LoadedSource none = sources[1];
  for (EvalTake& t : none.takes) {
    TruthSpan far;  // long after the take ends
    far.start_s = 1000.0;
    far.end_s = 1001.0;
    t.truth = {far};
  }
  const LearnedPairWeights nothing = learn_pair_weights({none}, params, use, 0.5, context);
  CHECK(nothing.positives == 0);
  for (double w : nothing.weights) CHECK(w == 0.0);
}
