// live_input: what game code does with the runtime stream segmenter (stream_segmenter.h).
//
// A take file stands in for a live skeleton: every native frame's joint positions (forward
// kinematics) are pushed to a StreamSegmenter as a game would push its character's pose each
// tick, at real-time pace (--realtime) or as fast as possible. Each polled SegmentEvent becomes
// a game action from its Laban Effort: the eight basic Effort actions of Space, Weight and Time
// (Direct + Strong + Sudden = punch, Indirect + Light + Sustained = float, ...); when Space is
// neutral, Light + Sustained is a float, Strong + Sudden a punch, Strong + Sustained a press,
// Light + Sudden a flick; anything else is a plain gesture.
//
// Only the streaming part (create, make_context, push, poll, finish) is what a game copies; the
// take loading uses the authoring library to have something to stream.
//
//   live_input TAKE [--model FILE] [--asf FILE] [--realtime] [--seconds N]
//
// Exit code 0, or 1 with a one-line error (unreadable take or model, missing joints).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_stream_skeleton.h"
#include "labanseg/runtime/stream_segmenter.h"

using namespace labanseg;

namespace {

// The game's reaction to one motion: an action named from its Effort.
std::string action_for(const SegmentEvent& e) {
  const int space = e.element[static_cast<int>(EffortFactor::kSpace)];    // 0 indirect, 2 direct
  const int weight = e.element[static_cast<int>(EffortFactor::kWeight)];  // 0 light, 2 strong
  const int time = e.element[static_cast<int>(EffortFactor::kTime)];      // 0 sustained, 2 sudden
  if (weight == 1 || time == 1) return "gesture";
  const bool strong = weight == 2, sudden = time == 2;
  if (space == 1) {
    if (!strong && !sudden) return "float";
    if (strong && sudden) return "punch";
    return strong ? "press" : "flick";
  }
  const bool direct = space == 2;
  if (direct) return strong ? (sudden ? "punch" : "press") : (sudden ? "dab" : "glide");
  return strong ? (sudden ? "slash" : "wring") : (sudden ? "flick" : "float");
}

std::string effort_words(const SegmentEvent& e) {
  std::string words;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    if (e.element[f] == 1) continue;
    if (!words.empty()) words += " ";
    words += effort_element_name(static_cast<EffortFactor>(f), e.element[f]);
  }
  return words.empty() ? "neutral" : words;
}

struct Args {
  std::string take, model, asf;
  bool realtime = false;
  double seconds = 0.0;  // 0: the whole take
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--model") a.model = value();
    else if (arg == "--asf") a.asf = value();
    else if (arg == "--realtime") a.realtime = true;
    else if (arg == "--seconds") a.seconds = std::stod(value());
    else if (!arg.empty() && arg[0] == '-') throw InputError("unknown option " + arg);
    else if (a.take.empty()) a.take = arg;
    else throw InputError("expected one TAKE file, got also " + arg);
  }
  if (a.take.empty()) throw InputError("usage: live_input TAKE [--model FILE] [--asf FILE] [--realtime] [--seconds N]");
  return a;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int run(const Args& args) {
  LoadOptions load;
  load.asf_path = args.asf;
  const Take take = load_take(args.take, load);
  EffortModel model;
  if (!args.model.empty()) {
    model = read_effort_model_file(args.model);
    std::printf("model: %s\n", args.model.c_str());
  } else {
    model = load_synthetic_effort_model(SyntheticModelShape{});
    std::printf("model: untrained demonstration weights (pass --model FILE for a trained one)\n");
  }

  // Built once per skeleton: joint names -> roles, the input's rate.
  const TakeStreamSkeleton skeleton(take);
  StreamSegmenter segmenter;
  std::string message;
  const Status created =
      StreamSegmenter::create(model, skeleton.skeleton(), StreamOptions{}, segmenter, &message);
  if (created != Status::kOk) throw InputError(args.take + ": " + message);
  // One context per character, owned by the game.
  StreamContext character;
  if (segmenter.make_context(character) != Status::kOk) throw InputError("cannot make a stream context");
  std::printf("streaming %s: %d joints at %.0f Hz, %.1f s, %s; events come at least %.2f s after a motion ends\n",
              args.take.c_str(), take.skeleton.joint_count(), take.fps, take.duration_s(),
              args.realtime ? "real time" : "as fast as possible", segmenter.minimum_latency_frames() / 30.0);

  const WorldTracks world = forward_kinematics(take);
  std::vector<float> xyz(static_cast<std::size_t>(world.joint_count) * 3);
  SegmentEvent events[16];
  std::map<std::string, int> actions;
  std::vector<double> latencies;
  int count = 0;
  auto handle = [&](int n) {
    for (int k = 0; k < n; ++k) {
      const SegmentEvent& e = events[k];
      const std::string action = action_for(e);
      ++actions[action];
      latencies.push_back(e.latency_s);
      ++count;
      std::printf("#%-3u %-9s %6.2f-%6.2f s  %-28s conf %.2f  -> %-7s (confirmed at %.2f s, +%.2f s)\n", e.id,
                  limb_name(e.limb), e.start_s, e.end_s, effort_words(e).c_str(), e.confidence, action.c_str(),
                  e.confirmed_s, e.latency_s);
    }
  };
  const int frames = args.seconds > 0.0 ? std::min(take.frame_count, static_cast<int>(args.seconds * take.fps) + 1)
                                        : take.frame_count;
  const auto wall0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    const double t = f / take.fps;
    if (args.realtime) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
    for (int j = 0; j < world.joint_count; ++j) {
      for (int a = 0; a < 3; ++a) xyz[static_cast<std::size_t>(3 * j + a)] = static_cast<float>(world.position_at(f, j)[a]);
    }
    (void)segmenter.push(character, Span<const float>(xyz), t);  // odd input is counted, not fatal
    handle(segmenter.poll(character, Span<SegmentEvent>(events)));
  }
  (void)segmenter.finish(character);  // the character left: what the end allows
  for (int n; (n = segmenter.poll(character, Span<SegmentEvent>(events))) > 0;) handle(n);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const StreamStats& st = character.stats();
  std::printf("events: %d in %.2f s of motion (wall %.2f s); latency median %.2f s\n", count,
              (frames - 1) / take.fps, wall, median(latencies));
  std::printf("actions:");
  for (const auto& [name, n] : actions) std::printf(" %s=%d", name.c_str(), n);
  std::printf("\nstats: %llu frames pushed, %llu at 30 Hz, %llu invalid, %llu dropped, %llu restarts, %llu candidates\n",
              static_cast<unsigned long long>(st.frames_pushed), static_cast<unsigned long long>(st.frames30),
              static_cast<unsigned long long>(st.invalid_frames), static_cast<unsigned long long>(st.dropped_frames),
              static_cast<unsigned long long>(st.stream_restarts), static_cast<unsigned long long>(st.candidates_evaluated));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live_input: %s\n", e.what());
    return 1;
  }
}
