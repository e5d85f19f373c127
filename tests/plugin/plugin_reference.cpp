// plugin_reference: what the C++ library gives for a take, for the C ABI tests to compare with.
//
//   plugin_reference TAKE MODEL OUT_PREFIX [--skip-if-missing]
//
// Writes
//   OUT_PREFIX.positions  the take's joint world positions as the plugin is fed them (below);
//   OUT_PREFIX.events     the events of the C++ runtime's StreamSegmenter (default options: limb
//                         and body streams, started/ended/cancelled) fed those positions at
//                         t = frame / fps, polled after every push, then finish() — as
//                         live_input streams a take;
//   OUT_PREFIX.segments   make_method("lma") with default parameters on the take itself (the
//                         `labanseg segment` path: loader, forward kinematics in double).
// Text lines, numbers printed with %.17g (floats widened to double first) so they read back
// exactly. Positions file (host byte order): "LSPOS001" | u32 joints | u32 frames | f64 fps |
// per joint: u32 name length, name bytes, i32 parent | f32 xyz[frames][joints][3].
//
// --skip-if-missing: a missing TAKE (the shared data) prints "SKIPPED ..." and exits 0, or
// fails under LABANSEG_REQUIRE_DATA=1 (the tests' data convention).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/io/take_stream_skeleton.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/stream_segmenter.h"

using namespace labanseg;

namespace {

struct File {
  explicit File(const std::string& path, const char* mode) : f(std::fopen(path.c_str(), mode)) {
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
  }
  ~File() { std::fclose(f); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::FILE* f;
};

template <typename T>
void put(std::FILE* f, const T& v) {
  std::fwrite(&v, sizeof v, 1, f);
}

// One event per line: id motion kind stream limb label start_s end_s confirmed_s latency_s
// start_frame30 end_frame30 start_native_frame end_native_frame effort[12] confidence score
// deviation element[4] (labanseg_event's fields; c_stream_test.c and ctypes_stream.py read it).
void print_event(std::FILE* f, const SegmentEvent& e) {
  std::fprintf(f, "%u %u %d %d %d %d %.17g %.17g %.17g %.17g %lld %lld %lld %lld", e.id, e.motion,
               static_cast<int>(e.kind), static_cast<int>(e.stream), static_cast<int>(e.limb),
               static_cast<int>(e.label), e.start_s, e.end_s, e.confirmed_s, e.latency_s,
               e.start_frame30, e.end_frame30, e.start_native_frame, e.end_native_frame);
  for (float v : e.effort) std::fprintf(f, " %.17g", static_cast<double>(v));
  std::fprintf(f, " %.17g %.17g %.17g", static_cast<double>(e.confidence),
               static_cast<double>(e.score), static_cast<double>(e.deviation));
  for (std::int8_t el : e.element) std::fprintf(f, " %d", el);
  std::fprintf(f, "\n");
}

int limb_code(const std::string& limb) {
  for (int l = 0; l < kLimbCount; ++l) {
    if (limb == limb_name(static_cast<Limb>(l))) return l;
  }
  return 4;  // merged ("both")
}

int run(int argc, char** argv) {
  if (argc < 4)
    throw std::runtime_error("usage: plugin_reference TAKE MODEL OUT_PREFIX [--skip-if-missing]");
  const std::string take_path = argv[1], model_path = argv[2], out = argv[3];
  const bool skip_if_missing = argc > 4 && std::string(argv[4]) == "--skip-if-missing";
  if (skip_if_missing && !std::filesystem::exists(take_path)) {
    const char* required = std::getenv("LABANSEG_REQUIRE_DATA");
    if (required != nullptr && std::string(required) == "1") {
      std::fprintf(
          stderr,
          "plugin_reference: shared data required (LABANSEG_REQUIRE_DATA=1) but %s is missing\n",
          take_path.c_str());
      return 1;
    }
    std::printf("SKIPPED (no shared data): %s\n", take_path.c_str());
    return 0;
  }

  const Take take = load_take(take_path);
  const WorldTracks world = forward_kinematics(take);
  const EffortModel model = read_effort_model_file(model_path);
  const int joints = take.skeleton.joint_count();

  {  // positions
    File f(out + ".positions", "wb");
    std::fwrite("LSPOS001", 1, 8, f.f);
    put(f.f, static_cast<std::uint32_t>(joints));
    put(f.f, static_cast<std::uint32_t>(take.frame_count));
    put(f.f, take.fps);
    for (const Joint& j : take.skeleton.joints) {
      put(f.f, static_cast<std::uint32_t>(j.name.size()));
      std::fwrite(j.name.data(), 1, j.name.size(), f.f);
      put(f.f, static_cast<std::int32_t>(j.parent));
    }
    for (int fr = 0; fr < take.frame_count; ++fr) {
      for (int j = 0; j < joints; ++j) {
        for (int a = 0; a < 3; ++a) put(f.f, static_cast<float>(world.position_at(fr, j)[a]));
      }
    }
  }

  const RoleMap roles = take_roles(take);
  {  // the C++ runtime's events
    const TakeStreamSkeleton skeleton(take, roles);
    StreamSegmenter segmenter;
    std::string message;
    if (StreamSegmenter::create(model, skeleton.skeleton(), StreamOptions{}, segmenter, &message) !=
        Status::kOk) {
      throw std::runtime_error(message);
    }
    StreamContext context;
    if (segmenter.make_context(context) != Status::kOk)
      throw std::runtime_error("make_context failed");
    File f(out + ".events", "w");
    std::vector<float> xyz(static_cast<std::size_t>(joints) * 3);
    SegmentEvent events[16];
    int count = 0;
    for (int fr = 0; fr < take.frame_count; ++fr) {
      for (int j = 0; j < joints; ++j) {
        for (int a = 0; a < 3; ++a)
          xyz[static_cast<std::size_t>(3 * j + a)] =
              static_cast<float>(world.position_at(fr, j)[a]);
      }
      segmenter.push(context, Span<const float>(xyz), static_cast<double>(fr) / take.fps);
      const int n = segmenter.poll(context, Span<SegmentEvent>(events));
      for (int k = 0; k < n; ++k) print_event(f.f, events[k]);
      count += n;
    }
    segmenter.finish(context);
    for (int n; (n = segmenter.poll(context, Span<SegmentEvent>(events))) > 0; count += n) {
      for (int k = 0; k < n; ++k) print_event(f.f, events[k]);
    }
    const StreamStats& st = context.stats();
    std::printf(
        "%s: %d joints, %d frames at %g Hz; C++ runtime: %d events (motions: %llu started, %llu "
        "ended, %llu cancelled)\n",
        take_path.c_str(), joints, take.frame_count, take.fps, count,
        static_cast<unsigned long long>(st.motions_started),
        static_cast<unsigned long long>(st.motions_ended),
        static_cast<unsigned long long>(st.motions_cancelled));
  }

  {  // offline lma, as `labanseg segment`
    const BodyTracks tracks = make_body_tracks(take, roles);
    const auto method = make_method("lma");
    SegmentationInput input;
    input.take = &take;
    input.tracks = &tracks;
    input.effort_model = &model;
    input.threads = 1;
    const std::vector<Segment> segments = method->segment(input, resolve_params(*method, {}));
    File f(out + ".segments", "w");
    for (const Segment& s : segments) {
      std::fprintf(f.f, "%d %d %d %d %d %d %.17g %.17g %.17g", limb_code(s.limb),
                   s.has_effort ? 1 : 0, s.start_frame30, s.end_frame30,
                   tracks.native_frame(s.start_frame30), tracks.native_frame(s.end_frame30),
                   tracks.time_s(s.start_frame30), tracks.time_s(s.end_frame30), s.confidence);
      for (float v : s.effort) std::fprintf(f.f, " %.17g", static_cast<double>(v));
      std::fprintf(f.f, "\n");
    }
    std::printf("offline lma: %zu segments\n", segments.size());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plugin_reference: %s\n", e.what());
    return 1;
  }
}
