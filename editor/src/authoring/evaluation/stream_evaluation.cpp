#include "labanseg/authoring/evaluation/stream_evaluation.h"

#include <algorithm>
#include <cmath>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_stream_skeleton.h"
#include "labanseg/runtime/segment_band.h"

namespace labanseg {

StreamRun stream_take(const Take& take, const EffortModel& model, const StreamOptions& options, const RoleMap* roles) {
  const TakeStreamSkeleton skeleton = roles != nullptr ? TakeStreamSkeleton(take, *roles) : TakeStreamSkeleton(take);
  StreamSegmenter seg;
  std::string message;
  if (StreamSegmenter::create(model, skeleton.skeleton(), options, seg, &message) != Status::kOk) {
    throw InputError(take.source + ": " + message);
  }
  StreamContext ctx;
  if (seg.make_context(ctx) != Status::kOk) throw InputError(take.source + ": stream segmenter: cannot make a context");
  const WorldTracks world = forward_kinematics(take);
  std::vector<float> xyz(static_cast<std::size_t>(world.joint_count) * 3);
  StreamRun run;
  SegmentEvent buffer[32];
  auto drain = [&]() {
    for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) run.events.insert(run.events.end(), buffer, buffer + n);
  };
  for (int f = 0; f < take.frame_count; ++f) {
    for (int j = 0; j < world.joint_count; ++j) {
      const Eigen::Vector3d& p = world.position_at(f, j);
      for (int a = 0; a < 3; ++a) xyz[static_cast<std::size_t>(3 * j + a)] = static_cast<float>(p[a]);
    }
    (void)seg.push(ctx, Span<const float>(xyz), f / take.fps);
    drain();
  }
  (void)seg.finish(ctx);
  drain();
  run.stats = ctx.stats();
  return run;
}

StreamOptions stream_options_for_lma(const MethodParams& params) {
  StreamOptions o;
  auto get = [&](const char* name, double fallback) {
    const auto it = params.find(name);
    return it != params.end() ? it->second : fallback;
  };
  o.pruned_speed_threshold = get("pruned_speed_threshold", o.pruned_speed_threshold);
  o.select_threshold = get("select_threshold", o.select_threshold);
  o.min_peak_speed = get("min_peak_speed", o.min_peak_speed);
  o.length_prior_s = get("length_prior_s", o.length_prior_s);
  o.limbs = static_cast<int>(get("limbs", 4.0)) == 2 ? 2 : 0;
  for (int t = 0; t < kPairTermCount; ++t) {
    const std::string name = std::string("w_") + pair_term_name(static_cast<PairTerm>(t));
    o.weights[static_cast<std::size_t>(t)] = get(name.c_str(), o.weights[static_cast<std::size_t>(t)]);
  }
  return o;
}

MethodParams stream_lma_params(const SegmentationMethod& lma, MethodParams overrides) {
  const StreamOptions stream;
  overrides.emplace("pruned_speed_threshold", stream.pruned_speed_threshold);
  overrides.emplace("select_threshold", stream.select_threshold);
  return resolve_params(lma, overrides);
}

MethodParams lma_motion_level(MethodParams params) {
  params["behaviour_unexplained"] = 0.0;
  params["behaviour_motions"] = -1.0;
  params["behaviour_fraction"] = 0.0;
  return params;
}

double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

namespace {

// Consecutive spans (sorted by start) sharing more than a boundary frame.
int overlaps(std::vector<std::pair<long long, long long>> spans) {
  std::sort(spans.begin(), spans.end());
  int n = 0;
  for (std::size_t k = 1; k < spans.size(); ++k) n += spans[k].first < spans[k - 1].second ? 1 : 0;
  return n;
}

}  // namespace

StreamTakeFigures evaluate_stream_take(const EvalTake& take, const EffortModel& model, const MethodParams& params,
                                       const StreamOptions& options, double tolerance_s) {
  StreamTakeFigures fig;
  fig.take = take.path;
  const SegmentationMethod* lma = shared_method("lma");
  SegmentationInput input;
  input.take = &take.take;
  input.tracks = &take.tracks;
  input.effort_model = &model;
  const std::vector<Segment> offline = lma->segment(input, lma_motion_level(params));
  const std::vector<Segment> whole = lma->segment(input, params);
  fig.offline_segments = static_cast<int>(offline.size());
  fig.offline_whole_segments = static_cast<int>(whole.size());
  for (const Segment& s : offline) fig.offline_spans.push_back({s.start_frame30, s.end_frame30});

  const StreamRun run = stream_take(take.take, model, options);
  fig.stats = run.stats;
  std::vector<Segment> body;
  std::vector<std::pair<long long, long long>> body_spans;
  std::vector<std::pair<long long, long long>> limb_spans[kLimbCount];
  for (const SegmentEvent& e : run.events) {
    if (e.stream == SegmentStream::kBody) {
      if (e.kind == SegmentEventKind::kStarted) ++fig.started;
      if (e.kind == SegmentEventKind::kCancelled) ++fig.cancelled;
      if (e.kind != SegmentEventKind::kEnded) continue;
      Segment s;
      s.start_frame30 = static_cast<int>(e.start_frame30);
      s.end_frame30 = static_cast<int>(e.end_frame30);
      body.push_back(s);
      body_spans.push_back({e.start_frame30, e.end_frame30});
      fig.ended_spans.push_back({s.start_frame30, s.end_frame30});
      fig.latencies_s.push_back(e.latency_s);
    } else if (e.kind == SegmentEventKind::kEnded) {
      ++fig.limb_ended;
      limb_spans[static_cast<int>(e.limb)].push_back({e.start_frame30, e.end_frame30});
    }
  }
  fig.ended = static_cast<int>(body.size());
  fig.body_overlaps = overlaps(body_spans);
  for (auto& spans : limb_spans) fig.limb_overlaps += overlaps(spans);
  const MatchResult m = match_segments(to_time_spans(offline), to_time_spans(body), tolerance_s);
  fig.matched = m.counts.matched;
  fig.has_truth = !take.truth.empty();
  if (fig.has_truth) {
    fig.truth_spans = static_cast<int>(take.truth.size());
    fig.offline_counts = score_segments(offline, take.truth, tolerance_s, take.tracks.fps);
    fig.stream_counts = score_segments(body, take.truth, tolerance_s, take.tracks.fps);
    fig.offline_whole_counts = score_segments(whole, take.truth, tolerance_s, take.tracks.fps);
  }
  return fig;
}

}  // namespace labanseg
