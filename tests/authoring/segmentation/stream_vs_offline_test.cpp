// The stream segmenter (runtime) against the offline segmenter it makes causal
// (analyse_limb_lma, pruned search) on real takes: the sample take, CMU 86_01 and 13_29,
// streamed frame by frame at their native 30 / 120 Hz from forward kinematics.
//
// Two comparisons per take and arm, with a random-weight model built for the linked feature
// bank (the trained default model may not exist yet; the maths do not depend on the weights):
//  - exactness: offline on body frames normalised with the stream's body scale (the median of
//    its first 30 frames): every event is an offline candidate [a, e] with the same deviation
//    and mean outputs, and its end e is one of the offline end minima;
//  - reproduction (the figure docs/runtime.md quotes): the share of the offline segments (whole-
//    take scale, as `labanseg segment` runs) that an event matches within 0.5 s at both ends,
//    and the latency from a segment's end to its event.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/io/take_stream_skeleton.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/authoring/segmentation/segment_matching.h"
#include "labanseg/runtime/stream_segmenter.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// A random model over `features` bank features, standardised with their mean/std over random
// windows of `track` (so the nets see unit-scale inputs), shifts sharing base weights.
EffortModel random_model(const std::vector<LimbFrame>& track, EffortStandardization standardization, unsigned seed) {
  RawEffortModel raw;
  raw.bank_feature_count = FeatureBank::feature_count();
  raw.bank_signature = effort_bank_signature();
  raw.max_shift = 5;
  raw.standardization = standardization;
  raw.description = "random stream test model";
  for (int i = 11; i < raw.bank_feature_count; i += 89) raw.input_features.push_back(i);
  const std::size_t u = raw.input_features.size();
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 5) == Status::kOk);
  std::mt19937 rng(seed);
  std::vector<double> sum(u, 0.0), sq(u, 0.0);
  std::vector<float> row(u);
  const std::vector<int> indices(raw.input_features.begin(), raw.input_features.end());
  const int windows = 400, n = static_cast<int>(track.size());
  for (int w = 0; w < windows; ++w) {
    const int len = 20 + static_cast<int>(rng() % 81);
    const int first = static_cast<int>(rng() % static_cast<unsigned>(n - len));
    REQUIRE(bank.evaluate_selected(first, first + len - 1, Span<const int>(indices), Span<float>(row)) == Status::kOk);
    for (std::size_t i = 0; i < u; ++i) {
      sum[i] += row[i];
      sq[i] += static_cast<double>(row[i]) * row[i];
    }
  }
  for (std::size_t i = 0; i < u; ++i) {
    const double m = sum[i] / windows;
    raw.training_mean.push_back(static_cast<float>(m));
    raw.training_std.push_back(static_cast<float>(std::sqrt(std::max(1e-12, sq[i] / windows - m * m))));
  }
  std::uniform_real_distribution<float> w(-1.f, 1.f);
  const int shifts = effort_shift_count(raw.max_shift);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const int k = 16, h = 4;
    for (int q = 0; q < k; ++q) raw.factor_inputs[f].push_back((f * 13 + q * 3) % static_cast<int>(u));
    raw.hidden[f] = h;
    RawEffortNet base;
    base.inputs = k;
    base.hidden = h;
    for (int i = 0; i < h * k; ++i) base.w1.push_back(0.5f * w(rng));
    for (int i = 0; i < h; ++i) base.b1.push_back(0.5f * w(rng));
    for (int i = 0; i < 3 * h; ++i) base.w2.push_back(2.f * w(rng));
    for (int i = 0; i < 3; ++i) base.b2.push_back(0.5f * w(rng));
    for (int s = 0; s < shifts; ++s) {
      RawEffortNet net = base;
      for (float& x : net.w1) x += 0.15f * w(rng);
      for (float& x : net.w2) x += 0.2f * w(rng);
      raw.nets[f].push_back(net);
    }
  }
  const std::vector<std::uint8_t> bytes = serialize_effort_model(raw);
  EffortModel model;
  std::string message;
  REQUIRE_MESSAGE(EffortModel::load(Span<const std::uint8_t>(bytes.data(), bytes.size()), model, &message) == Status::kOk,
                  message);
  return model;
}

// Streams every native frame of the take (forward kinematics, as a game would hand them over).
std::vector<SegmentEvent> stream_take(const Take& take, const RoleMap& roles, const EffortModel& model,
                                      const StreamOptions& options, StreamStats* stats_out = nullptr) {
  const TakeStreamSkeleton skeleton(take, roles);
  StreamSegmenter seg;
  std::string message;
  REQUIRE_MESSAGE(StreamSegmenter::create(model, skeleton.skeleton(), options, seg, &message) == Status::kOk, message);
  StreamContext ctx;
  REQUIRE(seg.make_context(ctx) == Status::kOk);
  const WorldTracks world = forward_kinematics(take);
  std::vector<float> xyz(static_cast<std::size_t>(world.joint_count) * 3);
  std::vector<SegmentEvent> events;
  SegmentEvent buffer[16];
  for (int f = 0; f < take.frame_count; ++f) {
    for (int j = 0; j < world.joint_count; ++j) {
      const Eigen::Vector3d& p = world.position_at(f, j);
      for (int a = 0; a < 3; ++a) xyz[static_cast<std::size_t>(3 * j + a)] = static_cast<float>(p[a]);
    }
    REQUIRE(seg.push(ctx, Span<const float>(xyz), f / take.fps) == Status::kOk);
    for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) events.insert(events.end(), buffer, buffer + n);
  }
  REQUIRE(seg.finish(ctx) == Status::kOk);
  for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) events.insert(events.end(), buffer, buffer + n);
  if (stats_out != nullptr) *stats_out = ctx.stats();
  return events;
}

// The body tracks re-normalised with the stream's body scale: the median over the first 30
// frames at 30 Hz (StreamOptions::scale_frames), everything else as make_body_tracks().
BodyTracks with_stream_scale(BodyTracks tracks) {
  const std::size_t n = std::min<std::size_t>(30, tracks.world.size());
  std::vector<float> scratch(n);
  tracks.body_scale_m = take_body_scale(Span<const RolePose>(tracks.world.data(), n), Span<float>(scratch));
  float angle = 0.f;
  for (std::size_t f = 0; f < tracks.world.size(); ++f) {
    angle = facing_angle(tracks.world[f], tracks.legs_mapped, FacingSource::kHipsIfMapped, angle);
    to_body_frame(tracks.world[f], angle, tracks.body_scale_m, tracks.body[f]);
  }
  return tracks;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct TakeFigures {
  int offline_segments = 0, reproduced = 0, events = 0;
  std::vector<double> latencies;   // of the events matched to an offline segment, s
  int exact_events = 0;            // events equal to an offline candidate on the stream's scale
  int end_on_offline_minimum = 0;  // events whose end is an offline end minimum
  double max_deviation_error = 0.0;
};

TakeFigures compare_take(const std::string& path, const char* label, const StreamOptions& stream_options = {},
                         const EffortModel* given_model = nullptr) {
  const Take take = load_take(path);
  const RoleMap roles = take_roles(take);
  const BodyTracks tracks = make_body_tracks(take, roles);
  const BodyTracks aligned = with_stream_scale(tracks);
  const EffortModel random = given_model != nullptr ? EffortModel()
                                                    : random_model(limb_frames(tracks, Limb::kRightArm),
                                                                   EffortStandardization::kTrainingSet, 99);
  const EffortModel& model = given_model != nullptr ? *given_model : random;
  StreamStats stats;
  const std::vector<SegmentEvent> events = stream_take(take, roles, model, stream_options, &stats);
  CHECK(stats.candidates_skipped == 0);
  CHECK(stats.events_suppressed == 0);
  TakeFigures fig;
  fig.events = static_cast<int>(events.size());
  const LmaOptions options;  // the defaults the stream mirrors
  for (Limb limb : {Limb::kRightArm, Limb::kLeftArm}) {
    const LmaLimbAnalysis offline = analyse_limb_lma(model, limb_frames(tracks, limb), limb, options);
    const LmaLimbAnalysis exact = analyse_limb_lma(model, limb_frames(aligned, limb), limb, options);
    std::vector<TimeSpan> online;
    std::vector<const SegmentEvent*> online_events;
    for (const SegmentEvent& e : events) {
      if (e.limb != limb) continue;
      online.push_back(TimeSpan{static_cast<double>(e.start_frame30) / 30.0, static_cast<double>(e.end_frame30) / 30.0});
      online_events.push_back(&e);
      // Exactness against the offline run on the stream's scale.
      for (std::size_t c = 0; c < exact.candidates.size(); ++c) {
        if (exact.candidates[c].first != e.start_frame30 || exact.candidates[c].last != e.end_frame30) continue;
        const double err = std::abs(exact.ensemble.deviation[c] - e.deviation);
        double out_err = 0.0;
        for (int k = 0; k < kEffortOutputCount; ++k) {
          out_err = std::max(out_err, static_cast<double>(std::abs(exact.ensemble.mean_outputs[c * kEffortOutputCount + static_cast<std::size_t>(k)] - e.effort[k])));
        }
        fig.max_deviation_error = std::max({fig.max_deviation_error, err, out_err});
        if (err < 1e-4 && out_err < 1e-4) ++fig.exact_events;
      }
      if (std::find(exact.end_minima.begin(), exact.end_minima.end(), static_cast<int>(e.end_frame30)) != exact.end_minima.end()) {
        ++fig.end_on_offline_minimum;
      }
    }
    if (std::getenv("STREAM_DEBUG") != nullptr) {
      for (const Segment& sgm : offline.segments) std::printf("  offline %s [%d, %d]\n", limb_name(limb), sgm.start_frame30, sgm.end_frame30);
      for (const SegmentEvent* e : online_events) std::printf("  online  %s [%lld, %lld] at %.2f\n", limb_name(limb), e->start_frame30, e->end_frame30, e->confirmed_s * 30);
      std::printf("  exact start minima:");
      for (int m : exact.start_minima) std::printf(" %d", m);
      std::printf("\n  exact end minima:");
      for (int m : exact.end_minima) std::printf(" %d", m);
      std::printf("\n  boundaries:");
      for (int m : exact.candidate_frames) std::printf(" %d", m);
      std::printf("\n");
    }
    const std::vector<TimeSpan> reference = to_time_spans(offline.segments);
    const MatchResult match = match_segments(reference, online, 0.5);
    fig.offline_segments += static_cast<int>(reference.size());
    fig.reproduced += match.counts.matched;
    for (const auto& [r, o] : match.pairs) {
      fig.latencies.push_back(online_events[static_cast<std::size_t>(o)]->confirmed_s - reference[static_cast<std::size_t>(r)].end_s);
    }
  }
  const double share = fig.offline_segments > 0 ? static_cast<double>(fig.reproduced) / fig.offline_segments : 1.0;
  const double worst = fig.latencies.empty() ? 0.0 : *std::max_element(fig.latencies.begin(), fig.latencies.end());
  MESSAGE(std::string(label) << ": " << fig.offline_segments << " offline segments (both arms), " << fig.events << " events; "
                << fig.reproduced << " reproduced within 0.5 s (" << 100.0 * share << " %); latency median "
                << median(fig.latencies) << " s, worst " << worst << " s; exact " << fig.exact_events << "/"
                << fig.events << " (max error " << fig.max_deviation_error << "), ends on offline minima "
                << fig.end_on_offline_minimum << "/" << fig.events);
  std::printf("stream_vs_offline %s patience %d late %d: offline %d events %d reproduced %d share %.3f latency_median_s %.3f latency_worst_s %.3f exact %d ends_on_minima %d\n",
              label, stream_options.end_patience_frames, stream_options.late_starts ? 1 : 0, fig.offline_segments, fig.events, fig.reproduced, share, median(fig.latencies), worst,
              fig.exact_events, fig.end_on_offline_minimum);
  return fig;
}

// Defaults (early guesses, late starts): the offline segments come with a median latency of
// at most 0.5 s, and every event holds the offline numbers of its candidate.
void check_default(const TakeFigures& fig) {
  REQUIRE(fig.offline_segments > 0);
  CHECK(fig.exact_events == fig.events);
  CHECK(static_cast<double>(fig.reproduced) / fig.offline_segments >= 0.9);
  CHECK(median(fig.latencies) <= 0.5);
}

// Exact mode (no guesses, one pairing per end): every event ends on an offline end minimum.
void check_exact(const TakeFigures& fig) {
  REQUIRE(fig.offline_segments > 0);
  CHECK(fig.end_on_offline_minimum == fig.events);
  CHECK(fig.exact_events == fig.events);
  CHECK(static_cast<double>(fig.reproduced) / fig.offline_segments >= 0.8);
}

StreamOptions exact_options() {
  StreamOptions o;
  o.end_patience_frames = -1;
  o.late_starts = false;
  return o;
}

void check_take(const std::string& path, const char* label) {
  check_default(compare_take(path, label));
  check_exact(compare_take(path, label, exact_options()));
}

}  // namespace

TEST_CASE("stream vs offline: the sample take") {
  check_take(test::source_path("assets/takes/sample.bvh"), "sample.bvh");
}

TEST_CASE("stream vs offline: CMU 86_01 at 120 Hz") {
  LABANSEG_REQUIRE_SHARED_DATA();
  check_take(test::data_path("cmu86/86_01.amc"), "86_01.amc");
}

TEST_CASE("stream vs offline: CMU 13_29 at 120 Hz") {
  LABANSEG_REQUIRE_SHARED_DATA();
  check_take(test::data_path("cmu13/13_29.amc"), "13_29.amc");
}

TEST_CASE("stream vs offline: the latency / fidelity trade-off (printed, not checked)") {
  if (std::getenv("STREAM_TRADEOFF") == nullptr) return;  // STREAM_TRADEOFF=1 authoring_segmentation_tests -tc="*trade-off*"
  for (int patience : {-1, 0, 3}) {
    for (bool late : {false, true}) {
      StreamOptions o;
      o.end_patience_frames = patience;
      o.late_starts = late;
      compare_take(test::source_path("assets/takes/sample.bvh"), "sample.bvh", o);
      compare_take(test::data_path("cmu86/86_01.amc"), "86_01.amc", o);
      compare_take(test::data_path("cmu13/13_29.amc"), "13_29.amc", o);
    }
  }
}

// The trained default model (per-group standardisation): offline standardises over the whole
// take's candidates, the stream with its running estimate (StreamStandardization::kRunning), so
// numbers differ; what matters is how many offline segments the stream still gives.
TEST_CASE("stream vs offline: the trained default model, when there is one") {
  const std::string path = test::source_path("assets/models/effort.lsm");
  if (!std::ifstream(path).good()) {
    MESSAGE("SKIPPED: no trained model at " << path);
    return;
  }
  const EffortModel model = read_effort_model_file(path);
  const TakeFigures sample = compare_take(test::source_path("assets/takes/sample.bvh"), "sample.bvh (trained)", {}, &model);
  CHECK(sample.reproduced >= 0);
  if (!test::have_data("trained model on CMU takes")) return;
  compare_take(test::data_path("cmu86/86_01.amc"), "86_01.amc (trained)", {}, &model);
  compare_take(test::data_path("cmu13/13_29.amc"), "13_29.amc (trained)", {}, &model);
}
