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
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/activity_change.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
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

SegmentationInput input_of(const EvalTake& take, const EffortModel& model) {
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = &model;
  input.threads = 2;
  return input;
}

// CMU 86_01 with its motion spans, the committed model, and the input `lma` segments it from (two
// threads). Not ready (a message said why) in a clone without the model. Its input points into
// it: it is neither copied nor moved.
struct Take86_01 {
  std::optional<EffortModel> model = load_default_model();
  EvalTake take = load_eval_take(test::data_path("cmu86/86_01.amc"), test::data_path("cmu86/86_01.motions.csv"));
  SegmentationInput input = model ? input_of(take, *model) : SegmentationInput{};
  Take86_01() = default;
  Take86_01(const Take86_01&) = delete;
  Take86_01& operator=(const Take86_01&) = delete;
  bool ready() const { return model.has_value(); }
};

// Whether `segments` holds one spanning behaviour `b` exactly (a behaviour kept whole).
bool holds_behaviour(const std::vector<Segment>& segments, const Behaviour& b) {
  return std::any_of(segments.begin(), segments.end(), [&](const Segment& s) {
    return s.start_frame30 == b.start_frame30 && s.end_frame30 == b.end_frame30;
  });
}

// The first frames of the `behaviours` that `segments` holds whole, in order.
std::vector<int> whole_behaviour_starts(const std::vector<Segment>& segments, const std::vector<Behaviour>& behaviours) {
  std::vector<int> starts;
  for (const Behaviour& b : behaviours) {
    if (holds_behaviour(segments, b)) starts.push_back(b.start_frame30);
  }
  return starts;
}

}  // namespace

TEST_CASE("lma quality: lma's pair AUC on 86_01 beats lma-paper's") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take86_01 t;
  if (!t.ready()) return;
  const std::vector<EvalTake> takes{t.take};
  MethodContext context;
  context.effort_model = &*t.model;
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
  const std::vector<Segment> segs = lma->segment(t.input, resolve_params(*lma, {}));
  REQUIRE(!segs.empty());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    CHECK(segs[i].start_frame30 >= 0);
    CHECK(segs[i].end_frame30 < t.take.tracks.frame_count());
    CHECK(segs[i].end_frame30 - segs[i].start_frame30 + 1 >= 20);
    if (i > 0) CHECK(segs[i].start_frame30 >= segs[i - 1].end_frame30);
    CHECK(segs[i].has_effort);
  }
}

TEST_CASE("lma: the shared instance's cache answers a decoder change exactly as a fresh instance") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take86_01 t;
  if (!t.ready()) return;
  const SegmentationInput& input = t.input;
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
  // At the motion level (whole behaviours off), where a threshold's effect on the count shows.
  const MethodParams a = resolve_params(*shared, {{"behaviour_unexplained", 0.0}});
  const MethodParams b = resolve_params(*shared, {{"select_threshold", 2.0}, {"behaviour_unexplained", 0.0}});
  const MethodParams c = resolve_params(*shared, {{"pruned_speed_threshold", 1.0}, {"behaviour_unexplained", 0.0}});
  const std::vector<Segment> first = shared->segment(input, a);
  const std::vector<Segment> decoded = shared->segment(input, b);  // from the cache
  const std::vector<Segment> reanalysed = shared->segment(input, c);  // new analyses
  CHECK(decoded.size() < first.size());  // a higher threshold keeps fewer pairs
  const auto fresh = make_method("lma");
  CHECK(same(decoded, fresh->segment(input, b)));
  CHECK(same(reanalysed, fresh->segment(input, c)));
  CHECK(same(shared->segment(input, a), first));
  // With the shipped behaviour level too (its Effort is cached per take).
  const MethodParams shipped = resolve_params(*shared, {});
  CHECK(same(shared->segment(input, shipped), fresh->segment(input, shipped)));
}

TEST_CASE("lma: behaviour candidates join the decoder as whole stretches between activity changes") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take86_01 t;
  if (!t.ready()) return;
  const EvalTake& take = t.take;
  const SegmentationInput& input = t.input;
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
  const Take86_01 t;
  if (!t.ready()) return;
  const EvalTake& take = t.take;
  const SegmentationInput& input = t.input;
  const auto lma = make_method("lma");
  const std::vector<Segment> motions =
      lma->segment(input, resolve_params(*lma, {{"behaviour_motions", -1.0}, {"behaviour_unexplained", 0.0}}));
  const std::vector<Behaviour> behaviours = find_behaviours(take.tracks, lma_behaviour_options()).behaviours;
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
        lma->segment(input, resolve_params(*lma, {{"behaviour_motions", most}, {"behaviour_unexplained", 0.0}, {"behaviour_trim_s", 0.0}}));
    int whole = 0;
    for (const Behaviour& b : behaviours) {
      const auto is_b = [&](const Segment& s) { return s.start_frame30 == b.start_frame30 && s.end_frame30 == b.end_frame30; };
      const bool kept_whole = holds_behaviour(out, b);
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
  // are kept at every lower one too, and the shipped default is one of these settings. (Spans
  // untrimmed here, to compare them with the behaviours' own; the next cases test the trim.)
  auto kept_whole = [&](double share) {
    return whole_behaviour_starts(
        lma->segment(input, resolve_params(*lma, {{"behaviour_motions", -1.0}, {"behaviour_unexplained", share}, {"behaviour_trim_s", 0.0}})),
        behaviours);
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

TEST_CASE("lma: a whole behaviour's own activity gate keeps a slow bow whole that the decoder's gate drops") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::optional<EffortModel> model = load_default_model();
  if (!model) return;
  // A Bandai-Namco bow in the sad style: one slow 5.5 s bow, then the return to rest; its
  // fastest limb peaks under the decoder's 2 body units/s.
  EvalTake bow;
  bow.take = load_take(test::data_path("bandai1/dataset-1_bow_sad_001.bvh"));
  bow.tracks = make_body_tracks(bow.take, take_roles(bow.take));
  const SegmentationInput input = input_of(bow, *model);
  const auto lma = make_method("lma");
  const std::vector<Behaviour> behaviours = find_behaviours(bow.tracks, lma_behaviour_options()).behaviours;
  REQUIRE(!behaviours.empty());
  auto kept_whole = [&](double gate) {
    return whole_behaviour_starts(
        lma->segment(input, resolve_params(*lma, {{"behaviour_min_peak_speed", gate}, {"behaviour_trim_s", 0.0}})),
        behaviours);
  };
  // -1 reads the decoder's gate: min_peak_speed while min_peak_fraction is 0, as shipped.
  const MethodParams shipped = resolve_params(*lma, {});
  REQUIRE(shipped.at("min_peak_fraction") == 0.0);
  CHECK(kept_whole(-1.0) == kept_whole(shipped.at("min_peak_speed")));
  // Each behaviour's decision stands alone, so a lower gate keeps a superset whole.
  std::vector<int> previous;
  for (double gate : {4.0, 2.0, 1.0, 0.0}) {
    CAPTURE(gate);
    const std::vector<int> now = kept_whole(gate);
    for (int start : previous) CHECK(std::find(now.begin(), now.end(), start) != now.end());
    MESSAGE("sad bow, behaviour_min_peak_speed " << gate << ": " << now.size() << " of " << behaviours.size()
                                                 << " behaviours kept whole");
    previous = now;
  }
  // The bow (the first behaviour) is whole at a gate of 1 body unit/s, not at the decoder's.
  const std::vector<int> at_one = kept_whole(1.0), at_decoders = kept_whole(-1.0);
  CHECK(std::find(at_one.begin(), at_one.end(), behaviours.front().start_frame30) != at_one.end());
  CHECK(std::find(at_decoders.begin(), at_decoders.end(), behaviours.front().start_frame30) == at_decoders.end());
}

TEST_CASE("lma: a whole behaviour less behaviour_trim_s is the behaviour less it where it meets another") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take86_01 t;
  if (!t.ready()) return;
  const auto lma = make_method("lma");
  const std::vector<Behaviour> behaviours = find_behaviours(t.take.tracks, lma_behaviour_options()).behaviours;
  auto run = [&](double trim_s) { return lma->segment(t.input, resolve_params(*lma, {{"behaviour_trim_s", trim_s}})); };
  const std::vector<Segment> full = run(0.0), trimmed = run(0.5);
  const int trim = 15, last_frame = t.take.tracks.frame_count() - 1;  // 0.5 s at 30 Hz
  int whole = 0;
  for (const Behaviour& b : behaviours) {
    if (!holds_behaviour(full, b)) continue;
    ++whole;
    // The take's own ends stay; an end that meets another behaviour moves inwards.
    const int first = b.start_frame30 > 0 ? b.start_frame30 + trim : b.start_frame30;
    const int last = b.end_frame30 < last_frame ? b.end_frame30 - trim : b.end_frame30;
    CAPTURE(b.start_frame30);
    CHECK(std::any_of(trimmed.begin(), trimmed.end(), [&](const Segment& s) {
      return s.start_frame30 == first && s.end_frame30 == last && s.has_effort;
    }));
  }
  CHECK(whole >= 1);
  // Nothing else moves: the decoder's motions are the same with and without the trim.
  auto is_whole = [&](const Segment& s, int margin) {
    return std::any_of(behaviours.begin(), behaviours.end(), [&](const Behaviour& b) {
      return std::abs(s.start_frame30 - b.start_frame30) <= margin && std::abs(s.end_frame30 - b.end_frame30) <= margin;
    });
  };
  std::vector<std::pair<int, int>> motions_full, motions_trimmed;
  for (const Segment& s : full) {
    if (!is_whole(s, 0)) motions_full.emplace_back(s.start_frame30, s.end_frame30);
  }
  for (const Segment& s : trimmed) {
    if (!is_whole(s, trim)) motions_trimmed.emplace_back(s.start_frame30, s.end_frame30);
  }
  CHECK(motions_full == motions_trimmed);
}

TEST_CASE("lma: the behaviours it keeps whole are found at its own behaviour settings") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take86_01 t;
  if (!t.ready()) return;
  const auto lma = make_method("lma");
  // Shipped, lma reads lma_behaviour_options(), not BehaviourOptions' newer defaults.
  const BehaviourOptions shipped = lma_behaviour_options(resolve_params(*lma, {}));
  CHECK(shipped.activity_window_frames == lma_behaviour_options().activity_window_frames);
  CHECK(shipped.type_scale == lma_behaviour_options().type_scale);
  CHECK(shipped.refine_frames == lma_behaviour_options().refine_frames);
  CHECK(shipped.half_width_frames == lma_behaviour_options().half_width_frames);
  CHECK(shipped.pair_scale_floor == lma_behaviour_options().pair_scale_floor);
  // The kernel and the pair floor are parameters too (row lma_styled_behaviours).
  const BehaviourOptions styled =
      lma_behaviour_options(resolve_params(*lma, {{"behaviour_kernel_s", 1.5}, {"behaviour_pair_floor", 1.0}}));
  CHECK(styled.half_width_frames == 45);
  CHECK(styled.pair_scale_floor);
  // At the behaviour grid's newer choice (row lma_regridded_behaviours), untrimmed.
  const MethodParams regridded = resolve_params(
      *lma, {{"behaviour_window_s", 1.0}, {"behaviour_type_scale", 1.25}, {"behaviour_refine_s", 3.0}, {"behaviour_trim_s", 0.0}});
  const BehaviourOptions newer = lma_behaviour_options(regridded);
  CHECK(newer.activity_window_frames == 30);
  CHECK(newer.type_scale == 1.25);
  CHECK(newer.refine_frames == 90);
  const std::vector<Behaviour> at_newer = find_behaviours(t.take.tracks, newer).behaviours;
  const std::vector<Behaviour> at_shipped = find_behaviours(t.take.tracks, shipped).behaviours;
  const std::vector<Segment> segments = lma->segment(t.input, regridded);
  // Some behaviour kept whole has a span only the newer settings give (86_01's boundaries move
  // by up to 0.37 s between the two): the segmentation read the parameters, not a cached
  // behaviour set of the shipped ones.
  auto shipped_gives = [&](const Behaviour& b) {
    return std::any_of(at_shipped.begin(), at_shipped.end(), [&](const Behaviour& o) {
      return o.start_frame30 == b.start_frame30 && o.end_frame30 == b.end_frame30;
    });
  };
  int only_newer = 0;
  for (const Behaviour& b : at_newer) {
    if (holds_behaviour(segments, b) && !shipped_gives(b)) ++only_newer;
  }
  MESSAGE("86_01 at the newer behaviour settings: " << whole_behaviour_starts(segments, at_newer).size()
                                                    << " behaviours kept whole, " << only_newer << " of spans the shipped settings do not give");
  CHECK(only_newer >= 1);
  // Segmenting at the shipped settings again gives the shipped behaviours back (the cache is
  // keyed by the settings).
  const std::vector<Segment> again = lma->segment(t.input, resolve_params(*lma, {{"behaviour_trim_s", 0.0}}));
  for (const Behaviour& b : at_newer) {
    if (!shipped_gives(b)) CHECK_FALSE(holds_behaviour(again, b));
  }
}
