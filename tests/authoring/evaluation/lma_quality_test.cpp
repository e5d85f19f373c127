// `lma` against `lma-paper` on real data (issue 6): with the trained default model, the pair
// score of `lma` ranks the candidate pairs of CMU 86_01 that match a hand-made motion span
// above the others better than the paper's deviation does; and `lma`'s segments are valid.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/evaluation/evaluation.h"
#include "labanseg/authoring/segmentation/activity_change.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// The committed default model, or nothing (with a visible message) in a clone without it.
std::optional<EffortModel> load_default_model() {
  const std::string model_path = test::source_path("assets/models/effort.lsm");
  if (!std::ifstream(model_path).good()) {
    MESSAGE("SKIPPED: no trained model at " << model_path);
    return std::nullopt;
  }
  return read_effort_model_file(model_path);
}

}  // namespace

TEST_CASE("lma quality: lma's pair AUC on 86_01 beats lma-paper's") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::optional<EffortModel> default_model = load_default_model();
  if (!default_model) return;
  const EffortModel& model = *default_model;
  const std::vector<EvalTake> takes{load_eval_take(test::data_path("cmu86/86_01.amc"),
                                                   test::data_path("cmu86/86_01.motions.csv"))};
  MethodContext context;
  context.effort_model = &model;
  context.threads = 2;
  const auto lma = make_method("lma");
  const auto paper = make_method("lma-paper");
  const MethodEvaluation ours = evaluate_method(*lma, resolve_params(*lma, {}), takes, 0.5, context);
  // lma-paper's threshold before the benchmark tuned it to 0.1 body units/s (where 86_01 has
  // next to no candidate boundaries, and so no pairs to rank).
  const MethodEvaluation theirs =
      evaluate_method(*paper, resolve_params(*paper, {{"pruned_speed_threshold", 1.5}}), takes, 0.5, context);
  MESSAGE("pair AUC on 86_01: lma " << ours.pair_auc << " (" << ours.pairs << " pairs), lma-paper "
                                    << theirs.pair_auc << " (" << theirs.pairs << " pairs)");
  REQUIRE(std::isfinite(ours.pair_auc));
  REQUIRE(std::isfinite(theirs.pair_auc));
  CHECK(ours.pair_auc > theirs.pair_auc + 0.05);
  CHECK(ours.pair_auc > 0.6);

  // The global decoder's segments never overlap by more than a shared boundary frame and lie
  // in the take.
  SegmentationInput input;
  input.take = &takes.front().take;
  input.tracks = &takes.front().tracks;
  input.effort_model = &model;
  input.threads = 2;
  const std::vector<Segment> segs = lma->segment(input, resolve_params(*lma, {}));
  REQUIRE(!segs.empty());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    CHECK(segs[i].start_frame30 >= 0);
    CHECK(segs[i].end_frame30 < takes.front().tracks.frame_count());
    CHECK(segs[i].end_frame30 - segs[i].start_frame30 + 1 >= 20);
    if (i > 0) CHECK(segs[i].start_frame30 >= segs[i - 1].end_frame30);
    CHECK(segs[i].has_effort);
  }
}

TEST_CASE("lma: the shared instance's cache answers a decoder change exactly as a fresh instance") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::optional<EffortModel> default_model = load_default_model();
  if (!default_model) return;
  const EffortModel& model = *default_model;
  const EvalTake take = load_eval_take(test::data_path("cmu86/86_01.amc"), test::data_path("cmu86/86_01.motions.csv"));
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = &model;
  input.threads = 2;
  const SegmentationMethod* shared = shared_method("lma");
  REQUIRE(shared != nullptr);
  CHECK(shared_method("lma") == shared);
  CHECK(shared_method("no-such-method") == nullptr);
  auto same = [](const std::vector<Segment>& x, const std::vector<Segment>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].start_frame30 != y[i].start_frame30 || x[i].end_frame30 != y[i].end_frame30 ||
          x[i].limb != y[i].limb || x[i].effort != y[i].effort) {
        return false;
      }
    }
    return true;
  };
  const MethodParams a = resolve_params(*shared, {});
  const MethodParams b = resolve_params(*shared, {{"select_threshold", 2.0}});
  const MethodParams c = resolve_params(*shared, {{"pruned_speed_threshold", 1.0}});
  const std::vector<Segment> first = shared->segment(input, a);
  const std::vector<Segment> decoded = shared->segment(input, b);  // from the cache
  const std::vector<Segment> reanalysed = shared->segment(input, c);  // new analyses
  CHECK(decoded.size() < first.size());  // a higher threshold keeps fewer pairs
  const auto fresh = make_method("lma");
  CHECK(same(decoded, fresh->segment(input, b)));
  CHECK(same(reanalysed, fresh->segment(input, c)));
  CHECK(same(shared->segment(input, a), first));
}

TEST_CASE("lma: behaviour candidates join the decoder as whole stretches between activity changes") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::optional<EffortModel> default_model = load_default_model();
  if (!default_model) return;
  const EvalTake take = load_eval_take(test::data_path("cmu86/86_01.amc"), test::data_path("cmu86/86_01.motions.csv"));
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = &*default_model;
  input.threads = 2;
  const auto lma = make_method("lma");
  const std::vector<Segment> off = lma->segment(input, resolve_params(*lma, {}));
  // Worth far more than any pair: the decoder takes behaviours wherever the gate lets it.
  const std::vector<Segment> on =
      lma->segment(input, resolve_params(*lma, {{"behaviour_fraction", 0.5}, {"behaviour_score", 6.0}}));
  const std::vector<int> peaks = novelty_peaks(activity_novelty(pose_descriptors(take.tracks), 30), 0.5, 60);
  const int last = take.tracks.frame_count() - 1;
  auto at_change = [&](int f) {
    return f == 0 || f == last || std::find(peaks.begin(), peaks.end(), f) != peaks.end();
  };
  int long_ones = 0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    if (i > 0) CHECK(on[i].start_frame30 >= on[i - 1].end_frame30);
    CHECK(on[i].has_effort);
    if (on[i].end_frame30 - on[i].start_frame30 + 1 > 100) {  // longer than any pair candidate (3.33 s)
      ++long_ones;
      CHECK(at_change(on[i].start_frame30));
      CHECK(at_change(on[i].end_frame30));
    }
  }
  MESSAGE("86_01: " << off.size() << " segments without behaviour candidates, " << on.size() << " with ("
                    << long_ones << " longer than 3.33 s); " << peaks.size() << " activity changes");
  CHECK(long_ones >= 2);
  for (const Segment& s : off) CHECK(s.end_frame30 - s.start_frame30 + 1 <= 100);
}
