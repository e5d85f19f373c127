// The C ABI (plugin/include/labanseg/labanseg.h) called the way a binding calls it, mostly
// wrongly: null, freed, other-kind handles; wrong struct and buffer sizes; files that are not
// models; bad skeletons; and what must keep working (roles, a model from memory, objects freed
// in any order, streams on several threads, offline methods and parameters). Every failure must
// be a status plus a one-line message naming the function, never a crash (CI runs this under
// AddressSanitizer + UBSan). The take used is assets/takes/sample.bvh, read with the authoring
// loader; the plugin only ever sees names and float positions.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/labanseg.h"
#include "test_data.h"

namespace {

std::string message() {
  return labanseg_last_error_message();
}

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string model_path() {
  return labanseg::test::source_path("assets/models/effort.lsm");
}

// The sample take as a binding holds it: names, parents, fps, frame-major float positions.
struct SampleTake {
  std::vector<std::string> names;
  std::vector<const char*> name_ptrs;
  std::vector<int32_t> parents;
  double fps = 0.0;
  int frames = 0;
  std::vector<float> xyz;

  SampleTake() {
    const labanseg::Take take =
        labanseg::load_take(labanseg::test::source_path("assets/takes/sample.bvh"));
    const labanseg::WorldTracks world = labanseg::forward_kinematics(take);
    for (const labanseg::Joint& j : take.skeleton.joints) {
      names.push_back(j.name);
      parents.push_back(j.parent);
    }
    for (const std::string& n : names) name_ptrs.push_back(n.c_str());
    fps = take.fps;
    frames = take.frame_count;
    for (int f = 0; f < frames; ++f) {
      for (int j = 0; j < world.joint_count; ++j) {
        for (int a = 0; a < 3; ++a) xyz.push_back(static_cast<float>(world.position_at(f, j)[a]));
      }
    }
  }
  int joints() const { return static_cast<int>(names.size()); }
  const float* frame(int f) const {
    return xyz.data() + static_cast<std::size_t>(f) * names.size() * 3;
  }
  labanseg_skeleton_desc desc() const {
    labanseg_skeleton_desc d{};
    d.struct_size = sizeof d;
    d.joint_count = joints();
    d.joint_names = name_ptrs.data();
    d.parents = parents.data();
    d.native_fps = fps;
    return d;
  }
};

const SampleTake& sample() {
  static const SampleTake take;
  return take;
}

labanseg_model load_model() {
  labanseg_model m{};
  REQUIRE(labanseg_model_load_file(model_path().c_str(), &m) == LABANSEG_OK);
  return m;
}

labanseg_skeleton make_skeleton() {
  const labanseg_skeleton_desc d = sample().desc();
  labanseg_skeleton s{};
  REQUIRE(labanseg_skeleton_create(&d, &s) == LABANSEG_OK);
  return s;
}

// Pushes frames [first, last) of the sample at t = frame / fps; returns the events polled.
std::vector<labanseg_event> stream_frames(labanseg_stream stream, int first, int last,
                                          bool finish) {
  std::vector<labanseg_event> all;
  labanseg_event events[8];
  std::size_t n = 0;
  const std::size_t floats = static_cast<std::size_t>(sample().joints()) * 3;
  for (int f = first; f < last; ++f) {
    REQUIRE(labanseg_stream_push(stream, sample().frame(f), floats, f / sample().fps) ==
            LABANSEG_OK);
    REQUIRE(labanseg_stream_poll(stream, events, 8, sizeof(labanseg_event), &n) == LABANSEG_OK);
    all.insert(all.end(), events, events + n);
  }
  if (finish) {
    REQUIRE(labanseg_stream_finish(stream) == LABANSEG_OK);
    do {
      REQUIRE(labanseg_stream_poll(stream, events, 8, sizeof(labanseg_event), &n) == LABANSEG_OK);
      all.insert(all.end(), events, events + n);
    } while (n > 0);
  }
  return all;
}

bool one_line(const std::string& s) {
  return !s.empty() && s.find('\n') == std::string::npos;
}

// Every motion id 1..N: one STARTED first, then exactly one ENDED or CANCELLED of the same
// stream (after finish, none is left open). Returns how many ENDED events `stream` has.
int check_motions(const std::vector<labanseg_event>& events, int32_t stream) {
  struct Seen {
    int started = 0, closed = 0;
    int32_t stream = -1;
  };
  std::vector<Seen> motions;
  int ended = 0;
  for (const labanseg_event& e : events) {
    REQUIRE(e.motion >= 1);
    if (motions.size() < e.motion) motions.resize(e.motion);
    Seen& m = motions[e.motion - 1];
    if (e.kind == LABANSEG_EVENT_STARTED) {
      CHECK(m.started == 0);
      ++m.started;
      m.stream = e.stream;
      continue;
    }
    CHECK((e.kind == LABANSEG_EVENT_ENDED || e.kind == LABANSEG_EVENT_CANCELLED));
    CHECK(m.started == 1);
    CHECK(m.closed == 0);
    CHECK(m.stream == e.stream);
    ++m.closed;
    if (e.kind == LABANSEG_EVENT_ENDED && e.stream == stream) ++ended;
  }
  for (const Seen& m : motions) {
    CHECK(m.started == 1);
    CHECK(m.closed == 1);
  }
  return ended;
}

}  // namespace

TEST_CASE("plugin: versions, names and the last error are plain C data") {
  CHECK(labanseg_abi_version() == LABANSEG_ABI_VERSION);
  CHECK(std::string(labanseg_version_string()).find('.') != std::string::npos);
  CHECK(std::string(labanseg_status_name(LABANSEG_ERROR_INVALID_HANDLE)) == "invalid handle");
  volatile int unknown = 99;
  CHECK(std::string(labanseg_status_name(static_cast<labanseg_status>(unknown))) ==
        "unknown status");
  CHECK(std::string(labanseg_role_name(LABANSEG_ROLE_RIGHT_WRIST)) == "right_wrist");
  CHECK(std::string(labanseg_role_name(99)).empty());
  CHECK(std::string(labanseg_limb_name(LABANSEG_LIMB_MERGED)) == "both");
  CHECK(std::string(labanseg_limb_name(-1)).empty());
  CHECK(std::string(labanseg_effort_element_name(1, 2)) == "sudden");
  CHECK(std::string(labanseg_effort_element_name(4, 0)).empty());
  CHECK(std::string(labanseg_event_kind_name(LABANSEG_EVENT_STARTED)) == "started");
  CHECK(std::string(labanseg_event_kind_name(LABANSEG_EVENT_ENDED)) == "ended");
  CHECK(std::string(labanseg_event_kind_name(LABANSEG_EVENT_CANCELLED)) == "cancelled");
  CHECK(std::string(labanseg_event_kind_name(3)).empty());
  CHECK(std::string(labanseg_event_kind_name(-1)).empty());
  labanseg_stream_options o{};
  REQUIRE(labanseg_stream_options_default(&o) == LABANSEG_OK);
  CHECK(o.struct_size == sizeof o);
  CHECK(o.limbs == 0);  // arms and legs when the legs are mapped, else the arms
  CHECK(o.limb_streams == 1);
  CHECK(o.body_stream == 1);
  CHECK(o.commit_delay_frames == 4);
  CHECK(o.effort_window_frames == 20);
  CHECK(o.effort_after_frames == 0);
  CHECK(o.ranges_per_second == 9600.0);
  CHECK(o.event_capacity == 64);
  CHECK(o.pruned_speed_threshold == doctest::Approx(0.75));
  CHECK(o.select_threshold == doctest::Approx(-0.25));
  CHECK(o.min_peak_speed == doctest::Approx(2.0));
  CHECK(o.length_prior_s == doctest::Approx(1.5));
  CHECK(o.max_gap_s == doctest::Approx(0.5));
  CHECK(labanseg_last_error() == LABANSEG_OK);
  CHECK(message().empty());
}

TEST_CASE("plugin: null handles are refused by every call that takes one") {
  const labanseg_model m{};
  const labanseg_skeleton s{};
  const labanseg_stream c{};
  const labanseg_segmentation g{};
  labanseg_event e[1];
  std::size_t n = 99;
  float xyz[3] = {};
  double d = 0;
  int32_t i = 0;
  labanseg_role_map roles;
  labanseg_stream_stats stats;
  labanseg_segment seg;
  labanseg_stream out_stream{};
  char buffer[16];
  CHECK(labanseg_stream_push(c, xyz, 3, 0.0) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(message() == "labanseg_stream_push: stream is a null stream handle");
  CHECK(labanseg_last_error() == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_stream_poll(c, e, 1, sizeof e[0], &n) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(n == 0);
  CHECK(labanseg_stream_finish(c) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_stream_reset(c) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_stream_stats_get(c, &stats, sizeof stats) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_stream_minimum_latency_s(c, &d) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_stream_create(m, s, nullptr, &out_stream) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(message().find("model is a null model handle") != std::string::npos);
  CHECK(out_stream.id == 0);
  CHECK(labanseg_skeleton_roles(s, &roles) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_skeleton_joint_count(s, &i) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_model_description(m, buffer, sizeof buffer, nullptr) ==
        LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_segmentation_count(g, &n) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_segmentation_get(g, 0, 1, &seg, sizeof seg) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(one_line(message()));
  // Freeing a null handle is a no-op, like free(NULL).
  CHECK(labanseg_model_free(m) == LABANSEG_OK);
  CHECK(labanseg_skeleton_free(s) == LABANSEG_OK);
  CHECK(labanseg_stream_free(c) == LABANSEG_OK);
  CHECK(labanseg_segmentation_free(g) == LABANSEG_OK);
  // NULL out-pointers.
  CHECK(labanseg_model_load_file(model_path().c_str(), nullptr) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message() == "labanseg_model_load_file: out is NULL");
  CHECK(labanseg_stream_options_default(nullptr) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(labanseg_stream_poll(c, e, 1, sizeof e[0], nullptr) == LABANSEG_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("plugin: freed, double-freed and other-kind handles give INVALID_HANDLE, never a crash") {
  const labanseg_model model = load_model();
  const labanseg_skeleton skeleton = make_skeleton();
  labanseg_stream stream{};
  REQUIRE(labanseg_stream_create(model, skeleton, nullptr, &stream) == LABANSEG_OK);
  const std::size_t floats = static_cast<std::size_t>(sample().joints()) * 3;
  REQUIRE(labanseg_stream_push(stream, sample().frame(0), floats, 0.0) == LABANSEG_OK);

  // A model handle's id passed as a stream (a binding mixing up its integers).
  const labanseg_stream wrong{model.id};
  CHECK(labanseg_stream_push(wrong, sample().frame(1), floats, 0.01) ==
        LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(message().find("is not a stream handle") != std::string::npos);
  const labanseg_stream made_up{stream.id + 1000};
  CHECK(labanseg_stream_push(made_up, sample().frame(1), floats, 0.01) ==
        LABANSEG_ERROR_INVALID_HANDLE);

  REQUIRE(labanseg_stream_free(stream) == LABANSEG_OK);
  CHECK(labanseg_stream_push(stream, sample().frame(1), floats, 0.01) ==
        LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(message().find("labanseg_stream_push: stream (0x") == 0);
  CHECK(message().find("freed or unknown stream handle") != std::string::npos);
  labanseg_event e[4];
  std::size_t n = 7;
  CHECK(labanseg_stream_poll(stream, e, 4, sizeof e[0], &n) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(n == 0);
  CHECK(labanseg_stream_free(stream) == LABANSEG_ERROR_INVALID_HANDLE);  // double free
  CHECK(message().find("labanseg_stream_free") == 0);
  CHECK(labanseg_skeleton_free(labanseg_skeleton{model.id}) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_model_free(model) == LABANSEG_OK);
  CHECK(labanseg_model_free(model) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(labanseg_skeleton_free(skeleton) == LABANSEG_OK);
  labanseg_stream again{};
  CHECK(labanseg_stream_create(model, skeleton, nullptr, &again) == LABANSEG_ERROR_INVALID_HANDLE);
}

TEST_CASE("plugin: wrong sizes of structs, frames and buffers are refused with what was expected") {
  const labanseg_model model = load_model();
  const labanseg_skeleton skeleton = make_skeleton();
  labanseg_skeleton_desc d = sample().desc();
  labanseg_skeleton s{};
  d.struct_size = 24;
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("desc->struct_size is 24, expected 40") != std::string::npos);
  labanseg_stream_options o{};
  labanseg_stream_options_default(&o);
  o.struct_size -= 8;
  labanseg_stream stream{};
  CHECK(labanseg_stream_create(model, skeleton, &o, &stream) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("options->struct_size") != std::string::npos);
  labanseg_stream_options_default(&o);
  o.limbs = 3;
  CHECK(labanseg_stream_create(model, skeleton, &o, &stream) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(one_line(message()));

  REQUIRE(labanseg_stream_create(model, skeleton, nullptr, &stream) == LABANSEG_OK);
  const std::size_t floats = static_cast<std::size_t>(sample().joints()) * 3;
  CHECK(labanseg_stream_push(stream, sample().frame(0), floats - 3, 0.0) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  const std::string want = "labanseg_stream_push: joint_xyz holds " + std::to_string(floats - 3) +
                           " floats, expected " + std::to_string(floats) + " (" +
                           std::to_string(sample().joints()) + " joints x 3)";
  CHECK(message() == want);
  CHECK(labanseg_stream_push(stream, nullptr, floats, 0.0) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message() == "labanseg_stream_push: joint_xyz is NULL");
  CHECK(labanseg_stream_push(stream, sample().frame(0), floats, std::nan("")) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("timestamp_s is nan") != std::string::npos);
  // A frame of NaN joints is not an error: the stream holds the last good pose and counts it.
  std::vector<float> bad(floats, std::numeric_limits<float>::quiet_NaN());
  CHECK(labanseg_stream_push(stream, sample().frame(0), floats, 0.0) == LABANSEG_OK);
  CHECK(labanseg_stream_push(stream, bad.data(), floats, 1.0 / sample().fps) == LABANSEG_OK);
  labanseg_stream_stats stats{};
  CHECK(labanseg_stream_stats_get(stream, &stats, sizeof stats - 8) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  REQUIRE(labanseg_stream_stats_get(stream, &stats, sizeof stats) == LABANSEG_OK);
  CHECK(stats.wrong_size_frames == 2);
  CHECK(stats.nonfinite_timestamps == 1);
  CHECK(stats.invalid_frames == 1);
  CHECK(stats.frames_pushed == 5);

  labanseg_event e[2];
  std::size_t n = 0;
  CHECK(labanseg_stream_poll(stream, e, 2, sizeof(labanseg_event) - 4, &n) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("event_size is 148, expected 152") != std::string::npos);
  CHECK(labanseg_stream_poll(stream, nullptr, 2, sizeof(labanseg_event), &n) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(labanseg_stream_poll(stream, nullptr, 0, sizeof(labanseg_event), &n) == LABANSEG_OK);

  // Offline: the float count must be frames x joints x 3.
  labanseg_segmentation g{};
  const std::size_t frames = 200;
  CHECK(labanseg_segment_take(model, skeleton, sample().xyz.data(), frames * floats - 1, frames,
                              nullptr, &g) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("expected " + std::to_string(frames * floats)) != std::string::npos);
  CHECK(labanseg_segment_take(model, skeleton, sample().xyz.data(), 10 * floats, 10, nullptr, &g) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("segmenting needs at least 20") != std::string::npos);
  REQUIRE(labanseg_segment_take(model, skeleton, sample().xyz.data(), frames * floats, frames,
                                nullptr, &g) == LABANSEG_OK);
  std::size_t count = 0;
  REQUIRE(labanseg_segmentation_count(g, &count) == LABANSEG_OK);
  labanseg_segment seg{};
  CHECK(labanseg_segmentation_get(g, 0, 1, &seg, sizeof seg + 8) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(labanseg_segmentation_get(g, count, 1, &seg, sizeof seg) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("pass the end") != std::string::npos);
  CHECK(labanseg_segmentation_get(g, count, 0, nullptr, sizeof seg) == LABANSEG_OK);

  char small[4];
  std::size_t length = 0;
  CHECK(labanseg_model_description(model, small, sizeof small, &length) ==
        LABANSEG_ERROR_BUFFER_TOO_SMALL);
  CHECK(length > 3);
  CHECK(std::strlen(small) == 3);
  std::vector<char> big(length + 1);
  CHECK(labanseg_model_description(model, big.data(), big.size(), &length) == LABANSEG_OK);
  CHECK(std::strlen(big.data()) == length);

  labanseg_segmentation_free(g);
  labanseg_stream_free(stream);
  labanseg_skeleton_free(skeleton);
  labanseg_model_free(model);
}

TEST_CASE(
    "plugin: files that are not models give IO, CORRUPT_DATA or VERSION_MISMATCH with a byte "
    "offset") {
  const std::string dir = labanseg::test::scratch_dir("plugin_models");
  const std::vector<char> good = read_bytes(model_path());
  REQUIRE(good.size() > 1000);
  labanseg_model m{};

  CHECK(labanseg_model_load_file((dir + "/missing.lsm").c_str(), &m) == LABANSEG_ERROR_IO);
  CHECK(message().find("missing.lsm: cannot open") != std::string::npos);
  CHECK(labanseg_model_load_file(dir.c_str(), &m) == LABANSEG_ERROR_IO);  // a folder
  CHECK(labanseg_model_load_file(nullptr, &m) == LABANSEG_ERROR_INVALID_ARGUMENT);

  write_bytes(dir + "/text.lsm", std::vector<char>{'h', 'e', 'l', 'l', 'o', '\n'});
  CHECK(labanseg_model_load_file((dir + "/text.lsm").c_str(), &m) == LABANSEG_ERROR_CORRUPT_DATA);
  CHECK(message().find("text.lsm") != std::string::npos);
  CHECK(message().find("byte") != std::string::npos);
  CHECK(m.id == 0);

  write_bytes(dir + "/empty.lsm", {});
  CHECK(labanseg_model_load_file((dir + "/empty.lsm").c_str(), &m) == LABANSEG_ERROR_CORRUPT_DATA);

  // A BVH take is not a model either.
  CHECK(labanseg_model_load_file(labanseg::test::source_path("assets/takes/sample.bvh").c_str(),
                                 &m) == LABANSEG_ERROR_CORRUPT_DATA);
  CHECK(one_line(message()));

  std::vector<char> truncated(good.begin(), good.begin() + 100);
  write_bytes(dir + "/truncated.lsm", truncated);
  CHECK(labanseg_model_load_file((dir + "/truncated.lsm").c_str(), &m) ==
        LABANSEG_ERROR_CORRUPT_DATA);

  std::vector<char> flipped = good;
  flipped[200] = static_cast<char>(flipped[200] ^ 0x55);
  write_bytes(dir + "/flipped.lsm", flipped);
  CHECK(labanseg_model_load_file((dir + "/flipped.lsm").c_str(), &m) ==
        LABANSEG_ERROR_CORRUPT_DATA);
  CHECK(message().find("checksum") != std::string::npos);

  std::vector<char> version = good;
  version[8] = 9;  // the u32 format version after the 8-byte magic
  CHECK(labanseg_model_load_memory(version.data(), version.size(), &m) ==
        LABANSEG_ERROR_VERSION_MISMATCH);
  CHECK(message().find("labanseg_model_load_memory: memory:") == 0);

  CHECK(labanseg_model_load_memory(nullptr, 10, &m) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(labanseg_model_load_memory(good.data(), 0, &m) == LABANSEG_ERROR_CORRUPT_DATA);

  // The real thing, from memory: the same model as from the file.
  REQUIRE(labanseg_model_load_memory(good.data(), good.size(), &m) == LABANSEG_OK);
  labanseg_model f{};
  REQUIRE(labanseg_model_load_file(model_path().c_str(), &f) == LABANSEG_OK);
  char a[512], b[512];
  REQUIRE(labanseg_model_description(m, a, sizeof a, nullptr) == LABANSEG_OK);
  REQUIRE(labanseg_model_description(f, b, sizeof b, nullptr) == LABANSEG_OK);
  CHECK(std::string(a) == b);
  CHECK(m.id != f.id);
  labanseg_model_free(m);
  labanseg_model_free(f);
}

TEST_CASE("plugin: skeletons are validated and their roles come back") {
  SampleTake take = sample();
  labanseg_skeleton_desc d = take.desc();
  labanseg_skeleton s{};
  d.joint_count = 0;
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(labanseg_skeleton_create(nullptr, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  d = take.desc();
  d.native_fps = std::numeric_limits<double>::infinity();
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("native_fps") != std::string::npos);

  d = take.desc();
  std::vector<const char*> names = take.name_ptrs;
  names[3] = nullptr;
  d.joint_names = names.data();
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message() == "labanseg_skeleton_create: desc->joint_names[3] is NULL");
  names[3] = names[2];
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("repeats an earlier name") != std::string::npos);
  const std::string long_name(300, 'x');
  names[3] = long_name.c_str();
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("longer than 256 bytes") != std::string::npos);

  d = take.desc();
  std::vector<int32_t> parents = take.parents;
  parents[1] = 2;
  parents[2] = 1;  // a cycle
  d.parents = parents.data();
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("cycle") != std::string::npos);
  parents = take.parents;
  parents[4] = take.joints();
  CHECK(labanseg_skeleton_create(&d, &s) == LABANSEG_ERROR_INVALID_ARGUMENT);

  // Detected roles match the names (a BVH skeleton: LeftHand is the left wrist's joint).
  d = take.desc();
  REQUIRE(labanseg_skeleton_create(&d, &s) == LABANSEG_OK);
  labanseg_role_map roles{};
  REQUIRE(labanseg_skeleton_roles(s, &roles) == LABANSEG_OK);
  for (int r = 0; r < LABANSEG_REQUIRED_ROLE_COUNT; ++r) CHECK(roles.count[r] >= 1);
  const std::string left_wrist =
      take.names[static_cast<std::size_t>(roles.joint[LABANSEG_ROLE_LEFT_WRIST][0])];
  CHECK(left_wrist.find("Left") != std::string::npos);
  CHECK(roles.joint[LABANSEG_ROLE_LEFT_WRIST][1] == -1);
  int32_t joints = 0;
  REQUIRE(labanseg_skeleton_joint_count(s, &joints) == LABANSEG_OK);
  CHECK(joints == take.joints());

  // An explicit map wins: swap the wrists.
  labanseg_role_map swapped{};
  swapped.count[LABANSEG_ROLE_LEFT_WRIST] = 1;
  swapped.joint[LABANSEG_ROLE_LEFT_WRIST][0] = roles.joint[LABANSEG_ROLE_RIGHT_WRIST][0];
  d.roles = &swapped;
  labanseg_skeleton s2{};
  REQUIRE(labanseg_skeleton_create(&d, &s2) == LABANSEG_OK);
  labanseg_role_map back{};
  REQUIRE(labanseg_skeleton_roles(s2, &back) == LABANSEG_OK);
  CHECK(back.joint[LABANSEG_ROLE_LEFT_WRIST][0] == roles.joint[LABANSEG_ROLE_RIGHT_WRIST][0]);
  CHECK(back.joint[LABANSEG_ROLE_HEAD][0] == roles.joint[LABANSEG_ROLE_HEAD][0]);
  swapped.joint[LABANSEG_ROLE_LEFT_WRIST][0] = 1000;
  labanseg_skeleton s3{};
  CHECK(labanseg_skeleton_create(&d, &s3) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("roles->joint[5][0] (left_wrist) is 1000") != std::string::npos);

  // Names no role detector knows: the skeleton is made, the stream says which roles are missing.
  std::vector<std::string> plain;
  std::vector<const char*> plain_ptrs;
  for (int j = 0; j < take.joints(); ++j) plain.push_back("joint" + std::to_string(j));
  for (const std::string& n : plain) plain_ptrs.push_back(n.c_str());
  d = take.desc();
  d.joint_names = plain_ptrs.data();
  labanseg_skeleton unknown{};
  REQUIRE(labanseg_skeleton_create(&d, &unknown) == LABANSEG_OK);
  const labanseg_model model = load_model();
  labanseg_stream stream{};
  CHECK(labanseg_stream_create(model, unknown, nullptr, &stream) == LABANSEG_ERROR_MISSING_ROLE);
  CHECK(message().find("sternum") != std::string::npos);
  labanseg_segmentation g{};
  CHECK(labanseg_segment_take(model, unknown, take.xyz.data(), take.xyz.size(),
                              static_cast<std::size_t>(take.frames), nullptr,
                              &g) == LABANSEG_ERROR_MISSING_ROLE);
  CHECK(message().find("sternum") != std::string::npos);
  for (labanseg_skeleton k : {s, s2, unknown}) CHECK(labanseg_skeleton_free(k) == LABANSEG_OK);
  labanseg_model_free(model);
}

TEST_CASE("plugin: the last error is per thread") {
  labanseg_stream_push(labanseg_stream{}, nullptr, 0, 0.0);
  REQUIRE(labanseg_last_error() == LABANSEG_ERROR_INVALID_HANDLE);
  labanseg_status other = LABANSEG_ERROR_INTERNAL;
  std::string other_message = "unset";
  std::thread t([&] {
    other = labanseg_last_error();
    other_message = labanseg_last_error_message();
  });
  t.join();
  CHECK(other == LABANSEG_OK);
  CHECK(other_message.empty());
  CHECK(labanseg_last_error() == LABANSEG_ERROR_INVALID_HANDLE);  // still this thread's
}

TEST_CASE("plugin: a stream keeps its model and skeleton; streams on threads match one alone") {
  const labanseg_model model = load_model();
  const labanseg_skeleton skeleton = make_skeleton();
  labanseg_stream alone{}, a{}, b{};
  REQUIRE(labanseg_stream_create(model, skeleton, nullptr, &alone) == LABANSEG_OK);
  REQUIRE(labanseg_stream_create(model, skeleton, nullptr, &a) == LABANSEG_OK);
  REQUIRE(labanseg_stream_create(model, skeleton, nullptr, &b) == LABANSEG_OK);
  // The binding lets go of the model and skeleton first: the streams keep working.
  REQUIRE(labanseg_model_free(model) == LABANSEG_OK);
  REQUIRE(labanseg_skeleton_free(skeleton) == LABANSEG_OK);
  const int frames = std::min(sample().frames, static_cast<int>(25 * sample().fps));
  const std::vector<labanseg_event> reference = stream_frames(alone, 0, frames, true);
  REQUIRE(reference.size() >= 3);
  std::vector<labanseg_event> from_a, from_b;
  std::thread ta([&] { from_a = stream_frames(a, 0, frames, true); });
  std::thread tb([&] { from_b = stream_frames(b, 0, frames, true); });
  ta.join();
  tb.join();
  auto same = [](const std::vector<labanseg_event>& x, const std::vector<labanseg_event>& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), x.size() * sizeof(labanseg_event)) == 0;
  };
  CHECK(same(reference, from_a));
  CHECK(same(reference, from_b));
  for (const labanseg_event& e : reference) {
    CHECK(e.end_s >= e.start_s);
    CHECK(e.latency_s >= 0.0);
    CHECK(e.label == -1);
    CHECK((e.limb >= LABANSEG_LIMB_RIGHT_ARM && e.limb <= LABANSEG_LIMB_LEFT_LEG));
    CHECK((e.stream == LABANSEG_STREAM_LIMB || e.stream == LABANSEG_STREAM_BODY));
    if (e.kind != LABANSEG_EVENT_ENDED) CHECK(e.confidence == 0.f);
  }
  CHECK(check_motions(reference, LABANSEG_STREAM_BODY) >= 3);
  // reset() forgets: the same frames give the same events again.
  REQUIRE(labanseg_stream_reset(alone) == LABANSEG_OK);
  CHECK(same(reference, stream_frames(alone, 0, frames, true)));
  double latency = 0;
  REQUIRE(labanseg_stream_minimum_latency_s(alone, &latency) == LABANSEG_OK);
  CHECK(latency == doctest::Approx(11.0 / 30.0));  // 7 frames of lag + 4 of commit delay
  for (labanseg_stream s : {alone, a, b}) CHECK(labanseg_stream_free(s) == LABANSEG_OK);
}

TEST_CASE("plugin: stream options reach the runtime: streams, limbs, commit delay, work budget") {
  const labanseg_model model = load_model();
  const labanseg_skeleton skeleton = make_skeleton();
  const int frames = std::min(sample().frames, static_cast<int>(15 * sample().fps));
  auto run = [&](const labanseg_stream_options& o, double* latency) {
    labanseg_stream s{};
    REQUIRE(labanseg_stream_create(model, skeleton, &o, &s) == LABANSEG_OK);
    std::vector<labanseg_event> events = stream_frames(s, 0, frames, true);
    if (latency != nullptr) REQUIRE(labanseg_stream_minimum_latency_s(s, latency) == LABANSEG_OK);
    CHECK(labanseg_stream_free(s) == LABANSEG_OK);
    return events;
  };
  auto count = [](const std::vector<labanseg_event>& events, int32_t stream) {
    return std::count_if(events.begin(), events.end(),
                         [&](const labanseg_event& e) { return e.stream == stream; });
  };
  labanseg_stream_options defaults{};
  REQUIRE(labanseg_stream_options_default(&defaults) == LABANSEG_OK);
  const std::vector<labanseg_event> both = run(defaults, nullptr);
  CHECK(count(both, LABANSEG_STREAM_BODY) > 0);
  CHECK(count(both, LABANSEG_STREAM_LIMB) > 0);

  labanseg_stream_options o = defaults;
  o.limb_streams = 0;
  const std::vector<labanseg_event> body = run(o, nullptr);
  CHECK(count(body, LABANSEG_STREAM_LIMB) == 0);
  CHECK(check_motions(body, LABANSEG_STREAM_BODY) > 0);
  o = defaults;
  o.body_stream = 0;
  const std::vector<labanseg_event> limb = run(o, nullptr);
  CHECK(count(limb, LABANSEG_STREAM_BODY) == 0);
  CHECK(check_motions(limb, LABANSEG_STREAM_LIMB) > 0);
  o.limb_streams = 0;
  labanseg_stream none{};
  CHECK(labanseg_stream_create(model, skeleton, &o, &none) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("nothing to report") != std::string::npos);

  o = defaults;
  o.limbs = 2;  // the arms only
  for (const labanseg_event& e : run(o, nullptr))
    CHECK((e.limb == LABANSEG_LIMB_RIGHT_ARM || e.limb == LABANSEG_LIMB_LEFT_ARM));

  // The commit delay and the Effort after-window add to the latency frame for frame.
  double latency = 0.0;
  o = defaults;
  o.commit_delay_frames = 0;
  run(o, &latency);
  CHECK(latency == doctest::Approx(7.0 / 30.0));
  o.effort_after_frames = 10;
  run(o, &latency);
  CHECK(latency == doctest::Approx(17.0 / 30.0));

  // The work budget moves when events come, never what they say: each decoder's (the body's,
  // each limb's) events in order are the same decisions (ids and motion ids count events of
  // every decoder in the order they were queued, so they may differ).
  auto by_decoder = [](std::vector<labanseg_event> events) {
    std::stable_sort(events.begin(), events.end(),
                     [](const labanseg_event& a, const labanseg_event& b) {
                       const int ta = a.stream == LABANSEG_STREAM_BODY ? -1 : a.limb;
                       const int tb = b.stream == LABANSEG_STREAM_BODY ? -1 : b.limb;
                       return ta < tb;
                     });
    return events;
  };
  o = defaults;
  o.ranges_per_second = 0.0;
  const std::vector<labanseg_event> at_once = by_decoder(run(o, nullptr));
  const std::vector<labanseg_event> budgeted = by_decoder(both);
  REQUIRE(at_once.size() == budgeted.size());
  for (std::size_t k = 0; k < budgeted.size(); ++k) {
    const labanseg_event &a = at_once[k], &b = budgeted[k];
    CAPTURE(k);
    CHECK(a.kind == b.kind);
    CHECK(a.stream == b.stream);
    CHECK(a.limb == b.limb);
    CHECK(a.start_frame30 == b.start_frame30);
    CHECK(a.end_frame30 == b.end_frame30);
    for (int i = 0; i < LABANSEG_EFFORT_OUTPUT_COUNT; ++i)
      CHECK(a.effort[i] == doctest::Approx(b.effort[i]).epsilon(1e-5));
  }
  o.ranges_per_second = -1.0;
  CHECK(labanseg_stream_create(model, skeleton, &o, &none) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(one_line(message()));
  CHECK(labanseg_skeleton_free(skeleton) == LABANSEG_OK);
  CHECK(labanseg_model_free(model) == LABANSEG_OK);
}

TEST_CASE("plugin: offline methods, parameters and gaps") {
  const labanseg_model model = load_model();
  const labanseg_skeleton skeleton = make_skeleton();
  const SampleTake& take = sample();
  const std::size_t frames = static_cast<std::size_t>(take.frames);
  auto run = [&](labanseg_model m, const char* method, const char* params,
                 const std::vector<float>& xyz, std::vector<labanseg_segment>& out) {
    labanseg_offline_options o{};
    o.struct_size = sizeof o;
    o.method = method;
    o.params = params;
    labanseg_segmentation g{};
    const labanseg_status s =
        labanseg_segment_take(m, skeleton, xyz.data(), xyz.size(), frames, &o, &g);
    out.clear();
    if (s != LABANSEG_OK) return s;
    std::size_t n = 0;
    REQUIRE(labanseg_segmentation_count(g, &n) == LABANSEG_OK);
    out.resize(n);
    REQUIRE(labanseg_segmentation_get(g, 0, n, out.data(), sizeof(labanseg_segment)) ==
            LABANSEG_OK);
    REQUIRE(labanseg_segmentation_free(g) == LABANSEG_OK);
    return s;
  };
  std::vector<labanseg_segment> lma, velocity, smoother, gappy;
  REQUIRE(run(model, nullptr, nullptr, take.xyz, lma) == LABANSEG_OK);
  REQUIRE(lma.size() >= 5);
  for (const labanseg_segment& s : lma) {
    CHECK(s.has_effort == 1);
    CHECK(s.end_frame30 - s.start_frame30 + 1 >= 20);
    CHECK(s.end_s == doctest::Approx(static_cast<double>(s.end_frame30) / 30.0));
    CHECK((s.confidence >= 0.0 && s.confidence <= 1.0));
  }
  // A method that needs no model takes a null model handle.
  REQUIRE(run(labanseg_model{}, "velocity", nullptr, take.xyz, velocity) == LABANSEG_OK);
  CHECK(!velocity.empty());
  CHECK(velocity[0].has_effort == 0);
  CHECK(run(labanseg_model{}, "lma", nullptr, take.xyz, velocity) == LABANSEG_ERROR_INVALID_HANDLE);
  CHECK(run(model, "nope", nullptr, take.xyz, velocity) == LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message() == "labanseg_segment_take: unknown method 'nope'");
  // Parameters reach the method: heavier smoothing of lma-paper's boundary scores, fewer segments.
  std::vector<labanseg_segment> paper;
  REQUIRE(run(model, "lma-paper", nullptr, take.xyz, paper) == LABANSEG_OK);
  CHECK(run(model, "lma-paper", "sigma_frames=9, rise_threshold = 0.05", take.xyz, smoother) ==
        LABANSEG_OK);
  CHECK(smoother.size() < paper.size());
  CHECK(run(model, "lma", " sigma_frames = 3 ,", take.xyz, smoother) == LABANSEG_OK);
  CHECK(run(model, "lma", "no_such_param=1", take.xyz, smoother) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(message().find("no_such_param") != std::string::npos);
  CHECK(run(model, "lma", "sigma_frames=abc", take.xyz, smoother) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(run(model, "lma", "sigma_frames=99", take.xyz, smoother) ==
        LABANSEG_ERROR_INVALID_ARGUMENT);
  CHECK(one_line(message()));
  // NaN joints are gaps: segmentation still runs.
  std::vector<float> holes = take.xyz;
  for (std::size_t f = 100; f < 110; ++f)
    holes[f * static_cast<std::size_t>(take.joints()) * 3 + 5] = std::nanf("");
  CHECK(run(model, "lma", nullptr, holes, gappy) == LABANSEG_OK);
  CHECK(!gappy.empty());
  labanseg_skeleton_free(skeleton);
  labanseg_model_free(model);
}
