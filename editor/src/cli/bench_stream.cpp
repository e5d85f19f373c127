// `labanseg bench` cases for the runtime stream segmenter (bench_stream.h).
#include "bench_stream.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <vector>

#include "bench_cases.h"
#include "labanseg/authoring/evaluation/clip_chain.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_stream_skeleton.h"
#include "labanseg/runtime/stream_segmenter.h"

namespace labanseg::cli {
namespace {

struct PushTimes {
  std::vector<double> us;  // per push (+ poll), microseconds
  double total_s = 0.0;
  double duration_s = 0.0;  // of the take
  int events = 0;
  std::size_t context_bytes = 0;
};

// Streams the take once through a fresh context, timing every push + poll.
PushTimes time_take(const EffortModel& model, const Take& take, const StreamOptions& options) {
  const TakeStreamSkeleton skeleton(take);
  StreamSegmenter seg;
  std::string message;
  if (StreamSegmenter::create(model, skeleton.skeleton(), options, seg, &message) != Status::kOk) throw InputError(message);
  StreamContext ctx;
  if (seg.make_context(ctx) != Status::kOk) throw InputError("stream bench: cannot make a context");
  const WorldTracks world = forward_kinematics(take);
  std::vector<float> xyz(static_cast<std::size_t>(world.joint_count) * 3 * static_cast<std::size_t>(take.frame_count));
  for (int f = 0; f < take.frame_count; ++f) {
    for (int j = 0; j < world.joint_count; ++j) {
      for (int a = 0; a < 3; ++a) {
        xyz[(static_cast<std::size_t>(f) * world.joint_count + j) * 3 + a] = static_cast<float>(world.position_at(f, j)[a]);
      }
    }
  }
  PushTimes t;
  t.us.reserve(static_cast<std::size_t>(take.frame_count));
  t.context_bytes = ctx.memory_bytes();
  SegmentEvent events[16];
  const std::size_t stride = static_cast<std::size_t>(world.joint_count) * 3;
  for (int f = 0; f < take.frame_count; ++f) {
    const Span<const float> frame(xyz.data() + static_cast<std::size_t>(f) * stride, stride);
    const auto t0 = std::chrono::steady_clock::now();
    (void)seg.push(ctx, frame, f / take.fps);
    t.events += seg.poll(ctx, Span<SegmentEvent>(events));
    const auto t1 = std::chrono::steady_clock::now();
    t.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  for (double us : t.us) t.total_s += us * 1e-6;
  if (std::getenv("BENCH_STREAM_WORST")) {  // diagnosis: which pushes make the max (their index)
    std::vector<std::size_t> order(t.us.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return t.us[x] > t.us[y]; });
    for (std::size_t k = 0; k < 8 && k < order.size(); ++k) std::printf("    push %zu: %.0f us\n", order[k], t.us[order[k]]);
  }
  t.duration_s = take.duration_s();
  return t;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void print_line(const char* name, double figure, const char* unit, const char* relation, double target) {
  std::printf("%-44s %10.3f %-3s target %s %8.3f %-3s ratio %.3f\n", name, figure, unit, relation, target, unit,
              figure / target);
}

void report(const char* label, const PushTimes& t, bool per_core) {
  const double median = quantile(t.us, 0.5), p99 = quantile(t.us, 0.99), worst = quantile(t.us, 1.0);
  std::printf("  %s: %zu pushes, %d events, p99 %.1f us, max %.1f us, context %zu KiB\n", label, t.us.size(), t.events,
              p99, worst, t.context_bytes / 1024);
  char name[96];
  std::snprintf(name, sizeof name, "stream_push_%s (median, one character)", label);
  print_line(name, median, "us", "<=", 50.0);
  std::snprintf(name, sizeof name, "stream_push_%s (p99, one character)", label);
  print_line(name, p99, "us", "<=", 1000.0);
  std::snprintf(name, sizeof name, "stream_push_%s (max, one character)", label);
  print_line(name, worst, "us", "<=", 2000.0);
  if (per_core) {
    // One core spends total_s per duration_s of motion for one character.
    const double characters = t.duration_s / t.total_s;
    std::snprintf(name, sizeof name, "stream_characters (%s, one core)", label);
    print_line(name, characters, "chr", ">=", 1.0);
  }
}

}  // namespace

void bench_stream(const std::function<bool(const char*)>& wanted, const std::string& data_dir) {
  if (!wanted("stream")) return;
  std::string which;
  const EffortModel model = bench_effort_model(which);
  std::printf("(stream: model %s)\n", which.c_str());
  std::string sample = "assets/takes/sample.bvh";
#ifdef LABANSEG_SOURCE_DIR
  if (!std::filesystem::exists(sample)) sample = std::string(LABANSEG_SOURCE_DIR) + "/" + sample;
#endif
  // Medians of three runs of the whole take (the machine is noisy).
  auto best_of = [&](const Take& take, const StreamOptions& options) {
    std::vector<PushTimes> runs;
    for (int r = 0; r < 3; ++r) runs.push_back(time_take(model, take, options));
    std::sort(runs.begin(), runs.end(), [](const PushTimes& a, const PushTimes& b) { return a.total_s < b.total_s; });
    return runs[1];
  };
  // All at once (each push scores what it made ready) and spread (the default budget of
  // StreamOptions::ranges_per_second).
  StreamOptions at_once;
  at_once.ranges_per_second = 0.0;
  const StreamOptions spread;
  const Take sample_take = load_take(sample);
  report("30hz", best_of(sample_take, at_once), true);
  report("30hz_spread", best_of(sample_take, spread), false);
  const std::string amc = data_dir + "/cmu86/86_01.amc";
  if (std::filesystem::exists(amc)) {
    const Take take = load_take(amc);
    report("120hz", best_of(take, at_once), true);
    report("120hz_spread", best_of(take, spread), false);
    report("60hz_spread", best_of(resample_take(take, 60.0), spread), true);
  } else {
    std::printf("stream_push_120hz: skipped, no %s\n", amc.c_str());
  }
}

}  // namespace labanseg::cli
