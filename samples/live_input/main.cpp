// live_input: what game code does with the runtime stream segmenter (stream_segmenter.h).
//
// A take file stands in for a live skeleton: every native frame's joint positions (forward
// kinematics) are pushed to a StreamSegmenter as a game would push its character's pose each
// tick, at real-time pace (--realtime) or as fast as possible. The stream decides each motion
// once: `started` (provisional: a cue at most), then `ended` (final span and Laban Effort) or
// `cancelled` (the started is retracted). Game code acts on the `ended` events of the body
// stream (all limbs decoded together: the segments `labanseg segment` gives offline), as here:
// one line per motion with its span, limb, winning Effort element per factor, confidence and
// latency, and a game action named from the eight basic Effort actions of Space, Weight and Time
// (Direct + Strong + Sudden = punch, Indirect + Light + Sustained = float, ...; when Space is
// neutral, Light + Sustained is a float, Strong + Sudden a punch, Strong + Sustained a press,
// Light + Sudden a flick; anything else a plain gesture). --limbs also prints the per-limb
// streams' ended events (one arm's motion while the other keeps moving).
//
// Only the streaming part (create, make_context, push, poll, finish) is what a game copies; the
// take loading uses the authoring library to have something to stream.
//
//   live_input TAKE [--model FILE | --untrained] [--asf FILE] [--limbs] [--realtime] [--seconds N]
//
// The model: --model FILE, else the shipped assets/models/effort.lsm (under the working folder,
// else the source tree this sample was built from); --untrained: demonstration weights instead
// (synthetic_effort_model.h), whose Effort means nothing.
// Exit code 0, or 1 with a one-line error (unreadable take or model, missing joints).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/shipped_model.h"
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

// "Space direct, Time sudden, Weight strong, Flow bound": the winning element of each factor.
std::string effort_words(const SegmentEvent& e) {
  std::string words;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const auto factor = static_cast<EffortFactor>(f);
    std::string name = effort_factor_name(factor);
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    if (!words.empty()) words += ", ";
    words += name + " " + effort_element_name(factor, e.element[f]);
  }
  return words;
}

// The shipped model, found as the CLI finds it (shipped_model.h).
std::string shipped_model_path() {
#ifdef LABANSEG_SOURCE_DIR
  const std::string found = find_shipped_effort_model(LABANSEG_SOURCE_DIR);
#else
  const std::string found = find_shipped_effort_model(nullptr);
#endif
  if (found.empty()) {
    throw InputError(std::string("no Effort model at ") + kShippedEffortModel +
                     " (pass --model FILE, or --untrained for demonstration weights)");
  }
  return found;
}

struct Args {
  std::string take, model, asf;
  bool untrained = false;
  bool limbs = false;  // also print the per-limb streams' ended events
  bool realtime = false;
  double seconds = 0.0;  // 0: the whole take
};

Args parse(int argc, char** argv) {
  const char* usage =
      "usage: live_input TAKE [--model FILE | --untrained] [--asf FILE] [--limbs] [--realtime] "
      "[--seconds N]";
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--model")
      a.model = value();
    else if (arg == "--untrained")
      a.untrained = true;
    else if (arg == "--asf")
      a.asf = value();
    else if (arg == "--limbs")
      a.limbs = true;
    else if (arg == "--realtime")
      a.realtime = true;
    else if (arg == "--seconds")
      a.seconds = std::stod(value());
    else if (!arg.empty() && arg[0] == '-')
      throw InputError("unknown option " + arg + "; " + usage);
    else if (a.take.empty())
      a.take = arg;
    else
      throw InputError("expected one TAKE file, got also " + arg);
  }
  if (a.take.empty()) throw InputError(usage);
  if (a.untrained && !a.model.empty())
    throw InputError("--model and --untrained exclude each other");
  return a;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

EffortModel load_model(const Args& args) {
  if (args.untrained) {
    std::printf(
        "!!! UNTRAINED MODEL (--untrained): demonstration weights, the Effort below means nothing; "
        "drop --untrained to use the trained assets/models/effort.lsm !!!\n");
    return load_synthetic_effort_model(SyntheticModelShape{});
  }
  const std::string path = args.model.empty() ? shipped_model_path() : args.model;
  std::printf("model: %s\n", path.c_str());
  return read_effort_model_file(path);
}

// What one stream kind's events came to.
struct Tally {
  int ended = 0, cancelled = 0;
  std::vector<double> latencies_s;  // of the ended events
};

int run(const Args& args) {
  LoadOptions load;
  load.asf_path = args.asf;
  const EffortModel model = load_model(args);
  const Take take = load_take(args.take, load);

  // Built once per skeleton: joint names -> roles, the input's rate.
  const TakeStreamSkeleton skeleton(take);
  StreamOptions options;
  options.limb_streams = args.limbs;  // the body stream alone unless the limbs are asked for
  StreamSegmenter segmenter;
  std::string message;
  const Status created =
      StreamSegmenter::create(model, skeleton.skeleton(), options, segmenter, &message);
  if (created != Status::kOk) throw InputError(args.take + ": " + message);
  // One context per character, owned by the game.
  StreamContext character;
  if (segmenter.make_context(character) != Status::kOk)
    throw InputError("cannot make a stream context");
  std::printf(
      "streaming %s: %d joints at %.0f Hz, %.1f s, %s; an ended event comes at least %.2f s after "
      "its motion\n",
      args.take.c_str(), take.skeleton.joint_count(), take.fps, take.duration_s(),
      args.realtime ? "real time" : "as fast as possible",
      segmenter.minimum_latency_frames() / 30.0);

  const WorldTracks world = forward_kinematics(take);
  std::vector<float> xyz(static_cast<std::size_t>(world.joint_count) * 3);
  SegmentEvent events[16];
  Tally body, limb;
  auto handle = [&](int n) {
    for (int k = 0; k < n; ++k) {
      const SegmentEvent& e = events[k];
      Tally& tally = e.stream == SegmentStream::kBody ? body : limb;
      if (e.kind == SegmentEventKind::kCancelled) ++tally.cancelled;
      if (e.kind != SegmentEventKind::kEnded) continue;  // a started is provisional: no action
      ++tally.ended;
      tally.latencies_s.push_back(e.latency_s);
      std::printf("%s %6.2f-%6.2f s  %-9s  %-60s conf %.2f  latency %.2f s  -> %s\n",
                  e.stream == SegmentStream::kBody ? "body" : "limb", e.start_s, e.end_s,
                  limb_name(e.limb), effort_words(e).c_str(), e.confidence, e.latency_s,
                  action_for(e).c_str());
    }
  };
  const int frames = args.seconds > 0.0
                         ? std::min(take.frame_count, static_cast<int>(args.seconds * take.fps) + 1)
                         : take.frame_count;
  const auto wall0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    const double t = f / take.fps;
    if (args.realtime) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
    for (int j = 0; j < world.joint_count; ++j) {
      for (int a = 0; a < 3; ++a)
        xyz[static_cast<std::size_t>(3 * j + a)] = static_cast<float>(world.position_at(f, j)[a]);
    }
    (void)segmenter.push(character, Span<const float>(xyz), t);  // odd input is counted, not fatal
    handle(segmenter.poll(character, Span<SegmentEvent>(events)));
  }
  (void)segmenter.finish(character);  // the character left: what the end allows
  for (int n; (n = segmenter.poll(character, Span<SegmentEvent>(events))) > 0;) handle(n);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::printf("summary: %d motions ended, %d cancelled (body stream), latency median %.2f s",
              body.ended, body.cancelled, median(body.latencies_s));
  if (args.limbs)
    std::printf("; limb streams: %d ended, %d cancelled, latency median %.2f s", limb.ended,
                limb.cancelled, median(limb.latencies_s));
  std::printf("; in %.2f s of motion (wall %.2f s)\n", (frames - 1) / take.fps, wall);
  const StreamStats& st = character.stats();
  std::printf(
      "stats: %llu frames pushed, %llu at 30 Hz, %llu invalid, %llu dropped, %llu restarts, %llu "
      "candidates, "
      "%llu catch-ups\n",
      static_cast<unsigned long long>(st.frames_pushed),
      static_cast<unsigned long long>(st.frames30),
      static_cast<unsigned long long>(st.invalid_frames),
      static_cast<unsigned long long>(st.dropped_frames),
      static_cast<unsigned long long>(st.stream_restarts),
      static_cast<unsigned long long>(st.candidates_evaluated),
      static_cast<unsigned long long>(st.catch_ups));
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
