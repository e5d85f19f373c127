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
#include "labanseg/authoring/segmentation/behaviours.h"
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

// CMU 86_01 with its motion spans, and the input `lma` segments it from (two threads).
EvalTake load_86_01() {
  return load_eval_take(test::data_path("cmu86/86_01.amc"), test::data_path("cmu86/86_01.motions.csv"));
}
SegmentationInput input_of(const EvalTake& take, const EffortModel& model) {
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = &model;
  input.threads = 2;
  return input;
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
  const EvalTake take = load_86_01();
  const SegmentationInput input = input_of(take, *default_model);
  const auto lma = make_method("lma");
  // The motion level (whole behaviours off): pair candidates only.
  const std::vector<Segment> off = lma->segment(input, resolve_params(*lma, {{"behaviour_unexplained", 0.0}}));
  // Worth far more than any pair: the decoder takes behaviours wherever the gate lets it.
  const std::vector<Segment> on = lma->segment(
      input, resolve_params(*lma, {{"behaviour_fraction", 0.5}, {"behaviour_score", 6.0}, {"behaviour_unexplained", 0.0}}));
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

TEST_CASE("lma: a behaviour the decoder chose few motions in, or left mostly unexplained, becomes one motion instead") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::optional<EffortModel> default_model = load_default_model();
  if (!default_model) return;
  const EvalTake take = load_86_01();
  const SegmentationInput input = input_of(take, *default_model);
  const auto lma = make_method("lma");
  const std::vector<Segment> motions =
      lma->segment(input, resolve_params(*lma, {{"behaviour_motions", -1.0}, {"behaviour_unexplained", 0.0}}));
  const std::vector<Behaviour> behaviours = find_behaviours(take.tracks).behaviours;
  REQUIRE(behaviours.size() >= 5);  // walk, jump, walk, punch, walk, kick, punch (docs/behaviours.md)
  auto touches = [](const Segment& s, const Behaviour& b) {
    return s.start_frame30 <= b.end_frame30 && s.end_frame30 >= b.start_frame30;
  };
  auto same_span = [](const Segment& a, const Segment& b) {
    return a.start_frame30 == b.start_frame30 && a.end_frame30 == b.end_frame30 && a.limb == b.limb;
  };
  for (int most = 0; most <= 2; ++most) {
    CAPTURE(most);
    const std::vector<Segment> out =
        lma->segment(input, resolve_params(*lma, {{"behaviour_motions", most}, {"behaviour_unexplained", 0.0}}));
    int whole = 0;
    for (const Behaviour& b : behaviours) {
      const auto is_b = [&](const Segment& s) { return s.start_frame30 == b.start_frame30 && s.end_frame30 == b.end_frame30; };
      const bool kept_whole = std::any_of(out.begin(), out.end(), is_b);
      int touching = 0;
      for (const Segment& m : motions) {
        if (!touches(m, b)) continue;
        ++touching;
        // A behaviour kept whole replaces every motion it touches.
        if (kept_whole) CHECK(std::none_of(out.begin(), out.end(), [&](const Segment& s) { return same_span(s, m); }));
      }
      if (touching > most) CHECK_FALSE(kept_whole);  // several motions in it: they stay
      if (kept_whole) {
        ++whole;
        const Segment& s = *std::find_if(out.begin(), out.end(), is_b);
        CHECK(s.has_effort);
        CHECK(s.confidence >= 0.0);
        CHECK(s.confidence <= 1.0);
      }
    }
    // The rest are the decoder's motions, and nothing overlaps.
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (i > 0) CHECK(out[i].start_frame30 >= out[i - 1].end_frame30);
      const bool a_behaviour = std::any_of(behaviours.begin(), behaviours.end(), [&](const Behaviour& b) {
        return out[i].start_frame30 == b.start_frame30 && out[i].end_frame30 == b.end_frame30;
      });
      const bool a_motion = std::any_of(motions.begin(), motions.end(), [&](const Segment& m) { return same_span(m, out[i]); });
      CHECK((a_behaviour || a_motion));
    }
    MESSAGE("86_01, behaviour_motions " << most << ": " << whole << " of " << behaviours.size()
                                         << " behaviours kept whole; " << out.size() << " segments (" << motions.size()
                                         << " without)");
    if (most >= 1) CHECK(whole >= 1);
  }

  // By the share of activity the motions leave unexplained: the behaviours kept whole at a share
  // are kept at every lower one too, and the shipped default is one of these settings.
  auto kept_whole = [&](double share) {
    const std::vector<Segment> out =
        lma->segment(input, resolve_params(*lma, {{"behaviour_motions", -1.0}, {"behaviour_unexplained", share}}));
    std::vector<int> starts;
    for (const Behaviour& b : behaviours) {
      if (std::any_of(out.begin(), out.end(), [&](const Segment& s) {
            return s.start_frame30 == b.start_frame30 && s.end_frame30 == b.end_frame30;
          })) {
        starts.push_back(b.start_frame30);
      }
    }
    return starts;
  };
  const std::vector<int> loose = kept_whole(0.2), strict = kept_whole(0.9);
  for (int start : strict) CHECK(std::find(loose.begin(), loose.end(), start) != loose.end());
  const double shipped = resolve_params(*lma, {}).at("behaviour_unexplained");
  CHECK(shipped > 0.0);
  MESSAGE("86_01: " << loose.size() << " behaviours kept whole at share 0.2, " << strict.size() << " at 0.9, "
                    << kept_whole(shipped).size() << " at the shipped " << shipped);
  CHECK(loose.size() >= kept_whole(shipped).size());
  CHECK(kept_whole(shipped).size() >= 1);
}
