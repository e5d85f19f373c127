// The stream segmenter on a synthetic character with known motions: `ended` events where the
// motions are, every motion started once and then ended or cancelled once, no two segments of
// one stream overlapping, the same events whatever the input rate (30/60/90/120 Hz) and
// whatever the work budget per push, robustness to bad input (NaN joints, repeated /
// out-of-order timestamps, gaps, garbage), no allocation in push/poll after warm-up
// (counted), contexts on several threads giving the events each gives alone, and the
// streaming minima tracker against the offline decoder's definition. The online-vs-offline
// comparison on real takes is tests/authoring/evaluation/stream_vs_offline_test.cpp.
#include "labanseg/runtime/stream_segmenter.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "runtime/support/counting_allocator.h"
#include "labanseg/runtime/boundary_detector.h"
#include "labanseg/runtime/feature_bank.h"
#include "labanseg/runtime/skeleton_presets.h"

using namespace labanseg;

namespace {

// [SECTION] A synthetic character

const std::string_view kJointNames[] = {"Hips",        "Spine2",  "Head",       "LeftArm",  "LeftForeArm",
                                        "LeftHand",    "RightArm", "RightForeArm", "RightHand", "LeftUpLeg",
                                        "LeftLeg",     "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot"};
constexpr int kJoints = 15;

struct V3 {
  double x, y, z;
};
V3 add(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 mul(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double norm(V3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

// One arm's script: rest, then motions to targets and back, with minimum-jerk timing; the
// truth is the list of [start_s, end_s] of every move.
struct Move {
  double t0, t1;
  V3 from, to;
};
struct ArmScript {
  std::vector<Move> moves;
};

double min_jerk(double u) {
  u = std::min(1.0, std::max(0.0, u));
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

ArmScript make_script(double side, unsigned seed, double duration_s) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ArmScript s;
  const V3 rest{side * 0.25, 1.0, 0.05};
  V3 at = rest;
  double t = 0.5 + 0.5 * unit(rng);
  while (t < duration_s - 3.0) {
    const V3 target{side * (0.15 + 0.35 * unit(rng)), 1.15 + 0.45 * unit(rng), 0.25 + 0.3 * unit(rng)};
    const double out = 0.5 + 1.0 * unit(rng);
    s.moves.push_back({t, t + out, at, target});
    t += out + 0.3 + 0.5 * unit(rng);
    const double back = 0.5 + 1.0 * unit(rng);
    s.moves.push_back({t, t + back, target, rest});
    at = rest;
    t += back + 0.4 + 0.6 * unit(rng);
  }
  return s;
}

V3 wrist_at(const ArmScript& s, double side, double t) {
  V3 w{side * 0.25, 1.0, 0.05};
  for (const Move& m : s.moves) {
    if (t < m.t0) break;
    w = add(m.from, mul(sub(m.to, m.from), min_jerk((t - m.t0) / (m.t1 - m.t0))));
  }
  // Idle sway: a few millimetres, so that the hands never stand perfectly still.
  return add(w, V3{0.003 * std::sin(2.1 * t + side), 0.002 * std::sin(1.3 * t), 0.003 * std::cos(1.7 * t)});
}

// The elbow of a two-bone arm (bones 0.3 m) reaching from shoulder s to wrist w, bent down.
V3 elbow_for(V3 s, V3 w) {
  V3 d = sub(w, s);
  double len = norm(d);
  if (len > 0.59) {
    d = mul(d, 0.59 / len);
    len = 0.59;
  }
  const V3 mid = add(s, mul(d, 0.5));
  // A direction perpendicular to d, mostly downward.
  V3 down{0.0, -1.0, -0.2};
  const V3 u = mul(d, 1.0 / len);
  const double along = down.x * u.x + down.y * u.y + down.z * u.z;
  down = sub(down, mul(u, along));
  down = mul(down, 1.0 / norm(down));
  const double h = std::sqrt(std::max(0.0, 0.09 - 0.25 * len * len));
  return add(mid, mul(down, h));
}

struct Character {
  ArmScript left, right;
  double duration_s;
};

Character make_character(unsigned seed, double duration_s = 40.0) {
  return Character{make_script(1.0, seed, duration_s), make_script(-1.0, seed + 101, duration_s), duration_s};
}

void pose_at(const Character& c, double t, float* xyz) {
  const double sway = 0.01 * std::sin(0.7 * t);
  const V3 hips{sway, 0.95, 0.0}, sternum{sway, 1.35, 0.0}, head{sway, 1.62, 0.02};
  const V3 ls{0.2 + sway, 1.42, 0.0}, rs{-0.2 + sway, 1.42, 0.0};
  const V3 lw = add(wrist_at(c.left, 1.0, t), V3{sway, 0, 0}), rw = add(wrist_at(c.right, -1.0, t), V3{sway, 0, 0});
  const V3 pts[kJoints] = {hips,
                           sternum,
                           head,
                           ls,
                           elbow_for(ls, lw),
                           lw,
                           rs,
                           elbow_for(rs, rw),
                           rw,
                           {0.1 + sway, 0.9, 0.0},
                           {0.1 + sway, 0.5, 0.02},
                           {0.1 + sway, 0.08, 0.0},
                           {-0.1 + sway, 0.9, 0.0},
                           {-0.1 + sway, 0.5, 0.02},
                           {-0.1 + sway, 0.08, 0.0}};
  for (int j = 0; j < kJoints; ++j) {
    xyz[3 * j + 0] = static_cast<float>(pts[j].x);
    xyz[3 * j + 1] = static_cast<float>(pts[j].y);
    xyz[3 * j + 2] = static_cast<float>(pts[j].z);
  }
}

// [SECTION] A random Effort model for the linked feature bank (format: effort_model.h)

void u32(std::vector<std::uint8_t>& o, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) o.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void u64(std::vector<std::uint8_t>& o, std::uint64_t v) {
  u32(o, static_cast<std::uint32_t>(v));
  u32(o, static_cast<std::uint32_t>(v >> 32));
}
void f32(std::vector<std::uint8_t>& o, float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  u32(o, bits);
}

// Per-feature mean and std over random windows of a body-frame right-arm track of the character.
void feature_stats(const std::vector<int>& features, std::vector<float>& mean, std::vector<float>& sd) {
  const Character c = make_character(3, 30.0);
  std::vector<LimbFrame> track;
  float xyz[kJoints * 3];
  for (int f = 0; f < 900; ++f) {
    pose_at(c, f / 30.0, xyz);
    RolePose w;
    auto at = [&](int j) { return Vec3f{xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]}; };
    w[JointRole::kPelvis] = at(0), w[JointRole::kSternum] = at(1), w[JointRole::kHead] = at(2);
    w[JointRole::kLeftShoulder] = at(3), w[JointRole::kLeftElbow] = at(4), w[JointRole::kLeftWrist] = at(5);
    w[JointRole::kRightShoulder] = at(6), w[JointRole::kRightElbow] = at(7), w[JointRole::kRightWrist] = at(8);
    RolePose body;
    to_body_frame(w, 0.f, pose_body_scale(w), body);
    track.push_back(limb_frame(body, Limb::kRightArm));
  }
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 5) == Status::kOk);
  std::mt19937 rng(11);
  const std::size_t u = features.size();
  std::vector<double> sum(u, 0.0), sq(u, 0.0);
  std::vector<float> row(u);
  const int windows = 300;
  for (int w = 0; w < windows; ++w) {
    const int len = 20 + static_cast<int>(rng() % 81);
    const int first = static_cast<int>(rng() % static_cast<unsigned>(900 - len));
    REQUIRE(bank.evaluate_selected(first, first + len - 1, Span<const int>(features), Span<float>(row)) == Status::kOk);
    for (std::size_t i = 0; i < u; ++i) {
      sum[i] += row[i];
      sq[i] += static_cast<double>(row[i]) * row[i];
    }
  }
  mean.resize(u);
  sd.resize(u);
  for (std::size_t i = 0; i < u; ++i) {
    const double m = sum[i] / windows;
    mean[i] = static_cast<float>(m);
    sd[i] = static_cast<float>(std::sqrt(std::max(1e-12, sq[i] / windows - m * m)));
  }
}

// A model with `inputs` features spread over the bank, random weights shared by the shifts plus
// a per-shift perturbation (so the ensemble disagrees more where windows change more).
std::vector<std::uint8_t> random_model_blob(int max_shift, std::uint32_t standardization, unsigned seed, int stride) {
  const int bank = FeatureBank::feature_count();
  std::vector<int> features;
  for (int i = 7; i < bank; i += stride) features.push_back(i);
  std::vector<float> mean, sd;
  feature_stats(features, mean, sd);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> w(-1.f, 1.f);
  std::vector<std::uint8_t> p;
  u32(p, static_cast<std::uint32_t>(bank));
  u64(p, effort_bank_signature());
  u32(p, static_cast<std::uint32_t>(max_shift));
  u32(p, standardization);
  const std::string description = "random test model";
  u32(p, static_cast<std::uint32_t>(description.size()));
  p.insert(p.end(), description.begin(), description.end());
  const std::size_t u = features.size();
  u32(p, static_cast<std::uint32_t>(u));
  for (int f : features) u32(p, static_cast<std::uint32_t>(f));
  for (float m : mean) f32(p, m);
  for (float s : sd) f32(p, s);
  const int shifts = effort_shift_count(max_shift);
  for (int factor = 0; factor < kEffortFactorCount; ++factor) {
    const int k = 12, h = 4;
    u32(p, static_cast<std::uint32_t>(k));
    for (int q = 0; q < k; ++q) u32(p, static_cast<std::uint32_t>((factor * 11 + q * 3) % static_cast<int>(u)));
    u32(p, static_cast<std::uint32_t>(h));
    std::vector<float> w1(static_cast<std::size_t>(h * k)), b1(static_cast<std::size_t>(h)), w2(static_cast<std::size_t>(3 * h)), b2(3);
    for (float& x : w1) x = w(rng) * 0.6f;
    for (float& x : b1) x = w(rng) * 0.5f;
    for (float& x : w2) x = w(rng) * 2.f;
    for (float& x : b2) x = w(rng) * 0.5f;
    for (int sh = 0; sh < shifts; ++sh) {
      for (float x : w1) f32(p, x + 0.15f * w(rng));
      for (float x : b1) f32(p, x + 0.1f * w(rng));
      for (float x : w2) f32(p, x + 0.2f * w(rng));
      for (float x : b2) f32(p, x);
    }
  }
  std::vector<std::uint8_t> blob = {'L', 'S', 'E', 'F', 'F', 'O', 'R', 'T'};
  u32(blob, kEffortModelFormatVersion);
  u32(blob, 32);
  u64(blob, p.size());
  u64(blob, effort_model_checksum(Span<const std::uint8_t>(p.data(), p.size())));
  blob.insert(blob.end(), p.begin(), p.end());
  return blob;
}

const EffortModel& load_test_model(std::uint32_t standardization) {
  static EffortModel models[2];
  EffortModel& model = models[standardization];
  if (model.empty()) {
    // 46 inputs (the stream evaluates the selected features) or 636 (it evaluates them all).
    const std::vector<std::uint8_t> blob = random_model_blob(5, standardization, 42, standardization == 0 ? 97 : 7);
    std::string message;
    const Status s = EffortModel::load(Span<const std::uint8_t>(blob.data(), blob.size()), model, &message);
    if (s != Status::kOk) FAIL("test model: " << message);
  }
  return model;
}

// Training-set standardisation, 46 inputs; per-group (the stream's running estimate), 636 inputs.
const EffortModel& test_model() { return load_test_model(0); }
const EffortModel& per_group_model() { return load_test_model(1); }

StreamSkeleton skeleton(double fps) {
  StreamSkeleton s;
  s.joint_names = Span<const std::string_view>(kJointNames, kJoints);
  s.native_fps = fps;
  return s;
}

StreamSegmenter make_segmenter(double fps, StreamOptions options = {}) {
  StreamSegmenter seg;
  std::string message;
  const Status s = StreamSegmenter::create(test_model(), skeleton(fps), options, seg, &message);
  REQUIRE_MESSAGE(s == Status::kOk, message);
  return seg;
}

// Streams the character at `fps` for its whole duration, then finish(); returns every event.
std::vector<SegmentEvent> run(const StreamSegmenter& seg, StreamContext& ctx, const Character& c, double fps) {
  std::vector<SegmentEvent> all;
  SegmentEvent buffer[8];
  float xyz[kJoints * 3];
  const int frames = static_cast<int>(c.duration_s * fps);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    pose_at(c, t, xyz);
    REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), t) == Status::kOk);
    for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) all.insert(all.end(), buffer, buffer + n);
  }
  REQUIRE(seg.finish(ctx) == Status::kOk);
  for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) all.insert(all.end(), buffer, buffer + n);
  return all;
}

// The same decision: kind, stream, limb, span and numbers (not the ids, which count events of
// every stream in the order they were queued).
bool same_decision(const SegmentEvent& a, const SegmentEvent& b) {
  if (a.kind != b.kind || a.stream != b.stream || a.limb != b.limb || a.start_frame30 != b.start_frame30 ||
      a.end_frame30 != b.end_frame30) {
    return false;
  }
  if (std::abs(a.score - b.score) > 1e-5f) return false;
  if (std::abs(a.deviation - b.deviation) > 1e-5f || std::abs(a.confidence - b.confidence) > 1e-6f) return false;
  for (int k = 0; k < kEffortOutputCount; ++k) {
    if (std::abs(a.effort[k] - b.effort[k]) > 1e-5f) return false;
  }
  return true;
}

bool same_event(const SegmentEvent& a, const SegmentEvent& b) {
  return a.id == b.id && a.motion == b.motion && same_decision(a, b);
}

// Each stream's events in order (the body's, then each limb's): what one decoder decided.
std::vector<SegmentEvent> by_track(const std::vector<SegmentEvent>& events) {
  std::vector<SegmentEvent> out;
  for (int track = 0; track <= kLimbCount; ++track) {
    for (const SegmentEvent& e : events) {
      const int t = e.stream == SegmentStream::kBody ? 0 : 1 + static_cast<int>(e.limb);
      if (t == track) out.push_back(e);
    }
  }
  return out;
}

std::vector<SegmentEvent> of_kind(const std::vector<SegmentEvent>& events, SegmentEventKind kind, SegmentStream stream) {
  std::vector<SegmentEvent> out;
  for (const SegmentEvent& e : events) {
    if (e.kind == kind && e.stream == stream) out.push_back(e);
  }
  return out;
}

// Every motion: one `started` first, then exactly one `ended` or `cancelled`, of the same
// stream; no two `ended` segments of one limb stream, nor of the body stream, overlap (sharing
// a boundary frame is allowed).
void check_motions(const std::vector<SegmentEvent>& events) {
  struct Seen {
    int started = 0, closed = 0;
    SegmentStream stream = SegmentStream::kBody;
  };
  std::vector<Seen> motions;
  for (const SegmentEvent& e : events) {
    REQUIRE(e.motion >= 1);
    if (motions.size() < e.motion) motions.resize(e.motion);
    Seen& m = motions[e.motion - 1];
    if (e.kind == SegmentEventKind::kStarted) {
      CHECK(m.started == 0);
      ++m.started;
      m.stream = e.stream;
    } else {
      CHECK(m.started == 1);  // the start came first
      CHECK(m.closed == 0);
      CHECK(m.stream == e.stream);
      ++m.closed;
    }
  }
  for (const Seen& m : motions) {
    CHECK(m.started == 1);
    CHECK(m.closed == 1);
  }
  std::vector<std::pair<long long, long long>> spans[kLimbCount + 1];
  for (const SegmentEvent& e : events) {
    if (e.kind != SegmentEventKind::kEnded) continue;
    spans[e.stream == SegmentStream::kBody ? kLimbCount : static_cast<int>(e.limb)].push_back({e.start_frame30, e.end_frame30});
  }
  for (auto& v : spans) {
    std::sort(v.begin(), v.end());
    for (std::size_t k = 1; k < v.size(); ++k) CHECK(v[k].first >= v[k - 1].second);
  }
}

void check_event_sane(const SegmentEvent& e, double min_latency_s) {
  CHECK(std::isfinite(e.start_s));
  CHECK(std::isfinite(e.latency_s));
  if (e.kind != SegmentEventKind::kEnded) {
    CHECK(e.end_s >= e.start_s);
    return;
  }
  CHECK(e.end_s > e.start_s);
  CHECK(e.score > 0.f);
  const long long len = e.end_frame30 - e.start_frame30 + 1;
  CHECK(len >= 20);
  CHECK(len <= 100);
  CHECK(e.confidence >= 0.f);
  CHECK(e.confidence <= 1.f);
  CHECK(std::isfinite(e.deviation));
  CHECK(e.latency_s >= min_latency_s - 1e-9);
  for (float v : e.effort) {
    CHECK(v >= 0.f);
    CHECK(v <= 1.f);
  }
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const float* o = &e.effort[3 * f];
    CHECK(o[e.element[f]] >= o[0]);
    CHECK(o[e.element[f]] >= o[1]);
    CHECK(o[e.element[f]] >= o[2]);
  }
}

}  // namespace

TEST_CASE("stream segmenter: create() refuses what it cannot run, with one-line messages") {
  StreamSegmenter seg;
  std::string message;
  const EffortModel empty;
  CHECK(StreamSegmenter::create(empty, skeleton(30), {}, seg, &message) == Status::kInvalidArgument);
  CHECK(seg.empty());
  const std::string_view no_arms[] = {"Hips", "Spine2", "Head", "LeftArm"};
  StreamSkeleton bad = skeleton(30);
  bad.joint_names = Span<const std::string_view>(no_arms, 4);
  CHECK(StreamSegmenter::create(test_model(), bad, {}, seg, &message) == Status::kMissingRole);
  CHECK(message.find("left_elbow") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(StreamSegmenter::create(test_model(), skeleton(0.0), {}, seg, &message) == Status::kInvalidArgument);
  StreamOptions options;
  options.max_gap_s = 0.0;
  CHECK(StreamSegmenter::create(test_model(), skeleton(30), options, seg, &message) == Status::kInvalidArgument);
  options = {};
  options.limbs = 3;
  CHECK(StreamSegmenter::create(test_model(), skeleton(30), options, seg, &message) == Status::kInvalidArgument);
  // An explicit role map wins over detection.
  RoleMap roles;
  const std::int32_t head = 0;  // the hips as "head": unusual but legal
  roles.assign(JointRole::kHead, Span<const std::int32_t>(&head, 1));
  StreamSkeleton mapped = skeleton(30);
  mapped.roles = &roles;
  REQUIRE(StreamSegmenter::create(test_model(), mapped, {}, seg, &message) == Status::kOk);
  CHECK(seg.roles().joint[static_cast<int>(JointRole::kHead)][0] == 0);
  CHECK(seg.roles().joint[static_cast<int>(JointRole::kRightWrist)][0] == 8);
  CHECK(seg.limb_count() == 4);  // the legs are mapped: arms and legs (StreamOptions::limbs = 0)
  // max(Rs 5 + 2, s 5 + 2 + effort_after_frames 0) + commit_delay_frames 4 = 11 frames.
  CHECK(seg.minimum_latency_frames() == 11);
  options = {};
  options.effort_after_frames = options.effort_window_frames + 1;
  CHECK(StreamSegmenter::create(test_model(), skeleton(30), options, seg, &message) == Status::kInvalidArgument);
  CHECK(message.find("effort_after_frames") != std::string::npos);
  options = {};
  options.limb_streams = options.body_stream = false;
  CHECK(StreamSegmenter::create(test_model(), skeleton(30), options, seg, &message) == Status::kInvalidArgument);
  StreamContext ctx;
  const float frame[kJoints * 3] = {};
  CHECK(seg.push(ctx, Span<const float>(frame, kJoints * 3), 0.0) == Status::kInvalidArgument);  // no context
}

TEST_CASE("stream segmenter: ended events lie on the scripted motions, each motion is decided once") {
  const StreamSegmenter seg = make_segmenter(30.0);
  StreamContext ctx;
  REQUIRE(seg.make_context(ctx) == Status::kOk);
  const Character c = make_character(7);
  const std::vector<SegmentEvent> events = run(seg, ctx, c, 30.0);
  const StreamStats& st = ctx.stats();
  const std::vector<SegmentEvent> body = of_kind(events, SegmentEventKind::kEnded, SegmentStream::kBody);
  const std::vector<SegmentEvent> limbs = of_kind(events, SegmentEventKind::kEnded, SegmentStream::kLimb);
  MESSAGE(events.size() << " events (" << body.size() << " body ended, " << limbs.size() << " limb ended, "
                        << st.motions_cancelled << " cancelled), " << st.candidates_evaluated << " candidates, "
                        << ctx.memory_bytes() / 1024 << " KiB context");
  if (std::getenv("STREAM_EVENTS") != nullptr) {
    for (const SegmentEvent& e : events) {
      std::printf("%s %s %s motion %u [%lld, %lld] at %.2f score %.2f\n", e.stream == SegmentStream::kBody ? "body" : "limb",
                  limb_name(e.limb), segment_event_kind_name(e.kind), e.motion, e.start_frame30, e.end_frame30,
                  e.confirmed_s * 30, e.score);
    }
    for (const Move& m : c.right.moves) std::printf("right move %.0f-%.0f\n", m.t0 * 30, m.t1 * 30);
  }
  REQUIRE(body.size() >= 6);
  REQUIRE(limbs.size() >= body.size());
  CHECK(st.events_confirmed == events.size());
  CHECK(st.motions_ended == body.size() + limbs.size());
  CHECK(st.frames30 == static_cast<std::uint64_t>(c.duration_s * 30.0));
  CHECK(st.invalid_frames == 0);
  CHECK(st.candidates_skipped == 0);
  check_motions(events);
  const double min_latency = seg.minimum_latency_frames() / 30.0;
  int near_truth = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const SegmentEvent& e = events[i];
    CAPTURE(i);
    CHECK(e.id == i + 1);
    if (i > 0) CHECK(e.confirmed_s >= events[i - 1].confirmed_s);
    if (e.kind != SegmentEventKind::kEnded) {
      check_event_sane(e, 0.0);
      continue;
    }
    // The scripted legs do not move: every segment is an arm's.
    CHECK((e.limb == Limb::kLeftArm || e.limb == Limb::kRightArm));
    check_event_sane(e, e.stream == SegmentStream::kBody ? min_latency : min_latency);
    if (e.stream != SegmentStream::kLimb) continue;
    // Both boundaries of a limb segment in the arm's pauses (speed minima sit at move edges and
    // in holds), not inside a scripted move (0.15 s in from its edges).
    const ArmScript& arm = e.limb == Limb::kLeftArm ? c.left : c.right;
    auto in_pause = [&](double t) {
      for (const Move& m : arm.moves) {
        if (t > m.t0 + 0.15 && t < m.t1 - 0.15) return false;
      }
      return true;
    };
    if (in_pause(e.start_s) && in_pause(e.end_s)) ++near_truth;
  }
  MESSAGE(near_truth << " of " << limbs.size() << " limb segments start and end in the arm's pauses");
  CHECK(near_truth >= static_cast<int>(limbs.size() * 8 / 10));
}

TEST_CASE("stream segmenter: the work budget per push moves when events come, never what they say") {
  const Character c = make_character(11, 30.0);
  std::vector<SegmentEvent> reference;
  for (double budget : {0.0, 120.0, 4800.0, 9600.0, 100000.0}) {  // ranges per second; 120: 2 a push at 60 Hz
    CAPTURE(budget);
    StreamOptions options;
    options.ranges_per_second = budget;
    const StreamSegmenter seg = make_segmenter(60.0, options);
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    const std::vector<SegmentEvent> all = run(seg, ctx, c, 60.0);
    check_motions(all);
    const std::vector<SegmentEvent> events = by_track(all);
    CHECK(ctx.stats().candidates_skipped == 0);
    if (budget == 120.0) CHECK(ctx.stats().catch_ups > 0);  // one range a push cannot keep up
    if (budget == 0.0) {
      reference = events;
      REQUIRE(reference.size() >= 6);
      continue;
    }
    REQUIRE(events.size() == reference.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
      CAPTURE(i);
      CHECK(same_decision(events[i], reference[i]));
      CHECK(events[i].confirmed_s >= reference[i].confirmed_s - 1e-9);
    }
  }
}

TEST_CASE("stream segmenter: 30, 60, 90 and 120 Hz input give the same decisions") {
  const Character c = make_character(9, 30.0);
  std::vector<SegmentEvent> reference;
  for (double fps : {30.0, 60.0, 90.0, 120.0}) {
    CAPTURE(fps);
    const StreamSegmenter seg = make_segmenter(fps);
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    const std::vector<SegmentEvent> events = by_track(run(seg, ctx, c, fps));
    CHECK(ctx.stats().frames30 == 900);
    CHECK(ctx.stats().dropped_frames == 0);
    if (fps == 30.0) {
      reference = events;
      REQUIRE(reference.size() >= 3);
      continue;
    }
    REQUIRE(events.size() == reference.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
      CAPTURE(i);
      CHECK(same_decision(events[i], reference[i]));
      CHECK(events[i].end_native_frame == std::llround(events[i].end_s * fps));
    }
  }
}

TEST_CASE("stream segmenter: bad joints, odd timestamps, gaps and garbage are counted, never fatal") {
  const StreamSegmenter seg = make_segmenter(60.0);
  const Character c = make_character(13, 30.0);
  float xyz[kJoints * 3];
  SegmentEvent buffer[16];
  std::vector<SegmentEvent> events;
  auto drain = [&](StreamContext& ctx) {
    for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) events.insert(events.end(), buffer, buffer + n);
  };

  SUBCASE("NaN joints, a repeated and an out-of-order timestamp, dropped frames") {
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    for (int f = 0; f < 1800; ++f) {
      const double t = f / 60.0;
      pose_at(c, t, xyz);
      if (f % 97 == 5) xyz[3 * 8 + 1] = std::nanf("");   // right hand lost for a frame
      if (f % 211 == 7) xyz[3 * 1] = 1e30f;              // sternum absurd
      if (f >= 600 && f < 606) continue;                 // six dropped frames (0.1 s)
      REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), t) == Status::kOk);
      if (f == 900) {
        REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), t) == Status::kOk);          // repeated
        REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), t - 0.05) == Status::kOk);   // out of order
      }
      drain(ctx);
    }
    REQUIRE(seg.finish(ctx) == Status::kOk);
    drain(ctx);
    const StreamStats& st = ctx.stats();
    CHECK(st.invalid_frames == 19 + 9);
    CHECK(st.repeated_timestamps == 1);
    CHECK(st.out_of_order_timestamps == 1);
    CHECK(st.dropped_frames == 6);
    CHECK(st.stream_restarts == 0);
    CHECK(st.frames30 == 900);
    CHECK(of_kind(events, SegmentEventKind::kEnded, SegmentStream::kBody).size() >= 3);
    check_motions(events);
  }

  SUBCASE("a gap longer than max_gap_s ends the stream and starts another") {
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    for (int f = 0; f < 1800; ++f) {
      const double t = f / 60.0 + (f >= 900 ? 2.0 : 0.0);
      pose_at(c, f / 60.0, xyz);
      REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), t) == Status::kOk);
      drain(ctx);
    }
    REQUIRE(seg.finish(ctx) == Status::kOk);
    drain(ctx);
    CHECK(ctx.stats().stream_restarts == 1);
    REQUIRE(events.size() >= 2);
    check_motions(events);
    bool after_gap = false;
    for (const SegmentEvent& e : events) {
      // Nothing spans the gap [15 s, 17 s).
      CHECK_FALSE((e.start_s < 15.0 && e.end_s > 15.0));
      after_gap = after_gap || e.start_s >= 17.0 - 1e-9;
    }
    CHECK(after_gap);
  }

  SUBCASE("garbage: random coordinates, timestamps, sizes") {
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> any(-3.f, 3.f);
    double t = 0.0;
    for (int f = 0; f < 3000; ++f) {
      pose_at(c, std::fmod(t, 30.0), xyz);
      const unsigned r = static_cast<unsigned>(rng() % 100);
      if (r < 10) {
        for (float& v : xyz) v = any(rng);
      } else if (r < 13) {
        xyz[rng() % (kJoints * 3)] = std::numeric_limits<float>::infinity();
      }
      double stamp = t;
      if (r == 50) stamp = std::nan("");
      if (r == 51) stamp = t - 20.0;  // clock restart
      if (r == 52) stamp = t + 5.0;   // gap
      const std::size_t size = r == 60 ? 7 : kJoints * 3;
      const Status s = seg.push(ctx, Span<const float>(xyz, size), stamp);
      CHECK((s == Status::kOk || s == Status::kInvalidArgument));
      if (r == 52) t += 5.0;
      t += 1.0 / 60.0 * (r == 70 ? 0.0 : (r == 71 ? 3.0 : 1.0));
      drain(ctx);
    }
    REQUIRE(seg.finish(ctx) == Status::kOk);
    drain(ctx);
    const StreamStats& st = ctx.stats();
    CHECK(st.nonfinite_timestamps > 0);
    CHECK(st.wrong_size_frames > 0);
    CHECK(st.stream_restarts > 0);
    CHECK(st.invalid_frames > 0);
    CHECK(st.events_suppressed == 0);
    for (const SegmentEvent& e : events) check_event_sane(e, 0.0);
    check_motions(events);
  }
}

TEST_CASE("stream segmenter: poll hands out what fits, a full queue drops the oldest") {
  StreamOptions options;
  options.event_capacity = 2;
  const StreamSegmenter seg = make_segmenter(30.0, options);
  StreamContext ctx;
  REQUIRE(seg.make_context(ctx) == Status::kOk);
  const Character c = make_character(7);
  float xyz[kJoints * 3];
  for (int f = 0; f < static_cast<int>(c.duration_s * 30); ++f) {
    pose_at(c, f / 30.0, xyz);
    REQUIRE(seg.push(ctx, Span<const float>(xyz, kJoints * 3), f / 30.0) == Status::kOk);
  }
  REQUIRE(seg.finish(ctx) == Status::kOk);
  const StreamStats& st = ctx.stats();
  REQUIRE(st.events_confirmed > 2);
  CHECK(st.events_dropped == st.events_confirmed - 2);
  SegmentEvent one[1];
  CHECK(seg.poll(ctx, Span<SegmentEvent>(one)) == 1);
  CHECK(one[0].id == st.events_confirmed - 1);  // the two newest were kept
  CHECK(seg.poll(ctx, Span<SegmentEvent>(one)) == 1);
  CHECK(one[0].id == st.events_confirmed);
  CHECK(seg.poll(ctx, Span<SegmentEvent>(one)) == 0);
}

TEST_CASE("stream segmenter: push, poll and finish do not allocate after warm-up") {
  // Both standardisations (training stats; the running estimate of per-group models), arms and
  // legs, NaN frames included.
  for (const bool per_group : {false, true}) {
    CAPTURE(per_group);
    StreamOptions options;
    options.limbs = 4;
    options.effort_after_frames = options.effort_window_frames;  // every window evaluated
    StreamSegmenter seg;
    std::string message;
    REQUIRE_MESSAGE(StreamSegmenter::create(per_group ? per_group_model() : test_model(), skeleton(120.0), options,
                                            seg, &message) == Status::kOk,
                    message);
    CHECK(seg.limb_count() == 4);
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    const Character c = make_character(21, 40.0);
    std::vector<float> xyz(kJoints * 3);
    SegmentEvent buffer[4];
    long allocations = 0;
    int events = 0;
    const int frames = static_cast<int>(c.duration_s * 120.0);
    for (int f = 0; f < frames; ++f) {
      const double t = f / 120.0;
      pose_at(c, t, xyz.data());
      if (f % 50 == 3) xyz[5] = std::nanf("");
      const long before = test::allocation_count();
      const Status s = seg.push(ctx, Span<const float>(xyz), t);
      const int n = seg.poll(ctx, Span<SegmentEvent>(buffer));
      allocations += test::allocation_count() - before;
      REQUIRE(s == Status::kOk);
      events += n;
    }
    const long before = test::allocation_count();
    REQUIRE(seg.finish(ctx) == Status::kOk);
    events += seg.poll(ctx, Span<SegmentEvent>(buffer));
    allocations += test::allocation_count() - before;
    CHECK(events > 0);
    CHECK(ctx.stats().candidates_evaluated > 50);
    // The context is warm from its creation: not one allocation, including the first frames.
    CHECK(allocations == 0);
  }
}

TEST_CASE("stream segmenter: contexts pushed from several threads give the events each gives alone") {
  const StreamSegmenter seg = make_segmenter(60.0);
  constexpr int kCharacters = 4;
  std::vector<Character> characters;
  for (int i = 0; i < kCharacters; ++i) characters.push_back(make_character(30 + static_cast<unsigned>(i), 25.0));
  std::vector<std::vector<SegmentEvent>> alone(kCharacters), together(kCharacters);
  for (int i = 0; i < kCharacters; ++i) {
    StreamContext ctx;
    REQUIRE(seg.make_context(ctx) == Status::kOk);
    alone[static_cast<std::size_t>(i)] = run(seg, ctx, characters[static_cast<std::size_t>(i)], 60.0);
  }
  std::vector<StreamContext> contexts(kCharacters);
  for (StreamContext& ctx : contexts) REQUIRE(seg.make_context(ctx) == Status::kOk);
  std::vector<std::thread> threads;
  std::vector<int> ok(kCharacters, 0);
  for (int i = 0; i < kCharacters; ++i) {
    threads.emplace_back([&, i] {
      const std::size_t k = static_cast<std::size_t>(i);
      std::vector<float> xyz(kJoints * 3);
      SegmentEvent buffer[8];
      const Character& c = characters[k];
      bool all_ok = true;
      for (int f = 0; f < static_cast<int>(c.duration_s * 60.0); ++f) {
        pose_at(c, f / 60.0, xyz.data());
        all_ok = seg.push(contexts[k], Span<const float>(xyz), f / 60.0) == Status::kOk && all_ok;
        for (int n; (n = seg.poll(contexts[k], Span<SegmentEvent>(buffer))) > 0;)
          together[k].insert(together[k].end(), buffer, buffer + n);
      }
      all_ok = seg.finish(contexts[k]) == Status::kOk && all_ok;
      for (int n; (n = seg.poll(contexts[k], Span<SegmentEvent>(buffer))) > 0;)
        together[k].insert(together[k].end(), buffer, buffer + n);
      ok[k] = all_ok ? 1 : 0;
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kCharacters; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    CAPTURE(i);
    CHECK(ok[k] == 1);
    REQUIRE(together[k].size() == alone[k].size());
    CHECK(!alone[k].empty());
    for (std::size_t e = 0; e < alone[k].size(); ++e) {
      CHECK(same_event(together[k][e], alone[k][e]));
      CHECK(together[k][e].confirmed_s == alone[k][e].confirmed_s);
    }
  }
}

TEST_CASE("stream segmenter: reset forgets the stream; a second run gives the same events") {
  const StreamSegmenter seg = make_segmenter(30.0);
  StreamContext ctx;
  REQUIRE(seg.make_context(ctx) == Status::kOk);
  const Character c = make_character(17, 20.0);
  const std::vector<SegmentEvent> first = run(seg, ctx, c, 30.0);
  seg.reset(ctx);
  CHECK(ctx.stats().frames_pushed == 0);
  const std::vector<SegmentEvent> second = run(seg, ctx, c, 30.0);
  REQUIRE(first.size() == second.size());
  for (std::size_t i = 0; i < first.size(); ++i) CHECK(same_event(first[i], second[i]));
}

// The offline decoder's definition of significant minima, written out independently (the
// runtime's significant_minima() now runs on MinimaTracker): the tracker must agree.
std::vector<int> reference_minima(const std::vector<float>& score, float threshold) {
  std::vector<int> finite;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (std::isfinite(score[i])) finite.push_back(static_cast<int>(i));
  }
  auto v = [&](std::size_t k) { return score[static_cast<std::size_t>(finite[k])]; };
  std::vector<std::size_t> minima;
  for (std::size_t k = 0; k < finite.size(); ++k) {
    const bool left = k == 0 || v(k) < v(k - 1);
    std::size_t right = k + 1;
    while (right < finite.size() && v(right) == v(k)) ++right;
    const bool lower = right == finite.size() || v(k) < v(right);
    if (left && lower && finite.size() > 1) minima.push_back(k);
  }
  std::vector<int> kept;
  for (std::size_t m = 0; m < minima.size(); ++m) {
    const std::size_t to = m + 1 < minima.size() ? minima[m + 1] : finite.size() - 1;
    float peak = v(minima[m]);
    for (std::size_t k = minima[m]; k <= to; ++k) peak = std::max(peak, v(k));
    if (peak - v(minima[m]) > threshold) kept.push_back(finite[minima[m]]);
  }
  return kept;
}

TEST_CASE("MinimaTracker confirms exactly the offline decoder's minima, as early as possible") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t n = 1 + rng() % 40;
    std::vector<float> score(n);
    for (float& s : score) {
      const unsigned r = static_cast<unsigned>(rng() % 10);
      s = r == 0 ? std::nanf("") : static_cast<float>(rng() % 6);  // plateaus and gaps
    }
    const float threshold = trial % 3 == 0 ? 0.f : (trial % 3 == 1 ? 1.5f : -0.5f);
    CAPTURE(trial);
    const std::vector<int> expected = reference_minima(score, threshold);
    CHECK(significant_minima(Span<const float>(score), threshold) == expected);
    // Streaming: each minimum is confirmed by the first sample rising above it by more than
    // the threshold (before the next minimum), never later.
    MinimaTracker tracker(threshold);
    std::vector<int> streamed;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(score[i])) continue;
      const int m = tracker.push(static_cast<int>(i), score[i]);
      if (m >= 0) {
        CHECK(score[i] - score[static_cast<std::size_t>(m)] > threshold);
        streamed.push_back(m);
      }
    }
    const int last = tracker.finish();
    if (last >= 0) streamed.push_back(last);
    CHECK(streamed == expected);
  }
}

// [SECTION] Live skeletons: the same character under each source's naming (skeleton_presets.h)

namespace {

// A source's skeleton for the character: each joint either carries one of the character's 15
// points (kJointNames order) or is a joint the method does not read (placed near the hips).
// `mean_of` joints: MediaPipe's pelvis and sternum are means, so the reference skeleton gets a
// joint at that mean.
struct LiveNaming {
  const char* source;
  std::vector<std::string_view> names;
  std::vector<int> point;  // per joint: index into the character's points, or -1
};

LiveNaming live_naming(SkeletonPreset preset) {
  // Which of the character's points each documented joint carries.
  static const std::pair<std::string_view, int> kOpenXr[] = {
      {"HIPS", 0}, {"CHEST", 1}, {"HEAD", 2}, {"LEFT_ARM_UPPER", 3}, {"LEFT_ARM_LOWER", 4}, {"LEFT_HAND_WRIST", 5},
      {"RIGHT_ARM_UPPER", 6}, {"RIGHT_ARM_LOWER", 7}, {"RIGHT_HAND_WRIST", 8}};
  static const std::pair<std::string_view, int> kKinect[] = {
      {"PELVIS", 0}, {"SPINE_CHEST", 1}, {"HEAD", 2}, {"SHOULDER_LEFT", 3}, {"ELBOW_LEFT", 4}, {"WRIST_LEFT", 5},
      {"SHOULDER_RIGHT", 6}, {"ELBOW_RIGHT", 7}, {"WRIST_RIGHT", 8}, {"HIP_LEFT", 9}, {"KNEE_LEFT", 10},
      {"ANKLE_LEFT", 11}, {"HIP_RIGHT", 12}, {"KNEE_RIGHT", 13}, {"ANKLE_RIGHT", 14}};
  static const std::pair<std::string_view, int> kMediaPipe[] = {
      {"nose", 2}, {"left_shoulder", 3}, {"left_elbow", 4}, {"left_wrist", 5}, {"right_shoulder", 6},
      {"right_elbow", 7}, {"right_wrist", 8}, {"left_hip", 9}, {"left_knee", 10}, {"left_ankle", 11},
      {"right_hip", 12}, {"right_knee", 13}, {"right_ankle", 14}};
  static const std::pair<std::string_view, int> kArKit[] = {
      {"root", -1}, {"hips_joint", 0}, {"left_upLeg_joint", 9}, {"left_leg_joint", 10}, {"left_foot_joint", 11},
      {"left_toes_joint", -1}, {"right_upLeg_joint", 12}, {"right_leg_joint", 13}, {"right_foot_joint", 14},
      {"spine_1_joint", -1}, {"spine_4_joint", -1}, {"spine_7_joint", 1}, {"left_shoulder_1_joint", -1},
      {"left_arm_joint", 3}, {"left_forearm_joint", 4}, {"left_hand_joint", 5}, {"right_shoulder_1_joint", -1},
      {"right_arm_joint", 6}, {"right_forearm_joint", 7}, {"right_hand_joint", 8}, {"neck_1_joint", -1},
      {"head_joint", 2}};
  static const std::pair<std::string_view, int> kUnreal[] = {
      {"root", -1}, {"pelvis", 0}, {"spine_01", -1}, {"spine_02", -1}, {"spine_03", 1}, {"clavicle_l", -1},
      {"upperarm_l", 3}, {"lowerarm_l", 4}, {"hand_l", 5}, {"clavicle_r", -1}, {"upperarm_r", 6},
      {"lowerarm_r", 7}, {"hand_r", 8}, {"neck_01", -1}, {"head", 2}, {"thigh_l", 9}, {"calf_l", 10},
      {"foot_l", 11}, {"thigh_r", 12}, {"calf_r", 13}, {"foot_r", 14}};
  static const std::pair<std::string_view, int> kMixamo[] = {
      {"mixamorig:Hips", 0}, {"mixamorig:Spine", -1}, {"mixamorig:Spine1", -1}, {"mixamorig:Spine2", 1},
      {"mixamorig:Head", 2}, {"mixamorig:LeftShoulder", -1}, {"mixamorig:LeftArm", 3},
      {"mixamorig:LeftForeArm", 4}, {"mixamorig:LeftHand", 5}, {"mixamorig:RightShoulder", -1},
      {"mixamorig:RightArm", 6}, {"mixamorig:RightForeArm", 7}, {"mixamorig:RightHand", 8},
      {"mixamorig:LeftUpLeg", 9}, {"mixamorig:LeftLeg", 10}, {"mixamorig:LeftFoot", 11},
      {"mixamorig:RightUpLeg", 12}, {"mixamorig:RightLeg", 13}, {"mixamorig:RightFoot", 14}};
  LiveNaming n{skeleton_preset_name(preset), {}, {}};
  const auto fill = [&n](Span<const std::pair<std::string_view, int>> carried, Span<const std::string_view> all) {
    if (all.empty()) {
      for (const auto& [name, p] : carried) {
        n.names.push_back(name);
        n.point.push_back(p);
      }
      return;
    }
    for (std::string_view name : all) {  // the API's whole array, in its order
      int p = -1;
      for (const auto& c : carried) p = c.first == name ? c.second : p;
      n.names.push_back(name);
      n.point.push_back(p);
    }
  };
  const Span<const std::string_view> all = skeleton_preset_joint_names(preset);
  switch (preset) {
    case SkeletonPreset::kOpenXrFbBody: fill(kOpenXr, all); break;
    case SkeletonPreset::kAzureKinect: fill(kKinect, all); break;
    case SkeletonPreset::kArKitBody: fill(kArKit, all); break;
    case SkeletonPreset::kMediaPipePose: fill(kMediaPipe, all); break;
    case SkeletonPreset::kUnrealMannequin: fill(kUnreal, all); break;
    case SkeletonPreset::kMixamo: fill(kMixamo, all); break;
    default: break;
  }
  return n;
}

// The reference: the character's own names for the points the source carries, and for
// MediaPipe a "Hips" at the mean of its hips and a "Spine2" at the mean of its shoulders (what
// its preset feeds the pelvis and sternum).
LiveNaming reference_naming(const LiveNaming& live) {
  LiveNaming ref{"reference", {}, {}};
  for (int p : live.point) {
    if (p >= 0) {
      ref.names.push_back(kJointNames[p]);
      ref.point.push_back(p);
    }
  }
  if (live.names.front() == "nose") {
    ref.names.push_back("Hips");
    ref.point.push_back(100);  // mean of points 9 and 12
    ref.names.push_back("Spine2");
    ref.point.push_back(101);  // mean of points 3 and 6
  }
  return ref;
}

std::vector<SegmentEvent> run_naming(const LiveNaming& naming, const Character& c) {
  StreamSkeleton s;
  s.joint_names = Span<const std::string_view>(naming.names.data(), naming.names.size());
  s.native_fps = 30.0;
  StreamSegmenter seg;
  std::string message;
  StreamOptions arms;  // the sources without legs (OpenXR upper body) and the reference alike
  arms.limbs = 2;
  REQUIRE_MESSAGE(StreamSegmenter::create(test_model(), s, arms, seg, &message) == Status::kOk, message);
  StreamContext ctx;
  REQUIRE(seg.make_context(ctx) == Status::kOk);
  std::vector<SegmentEvent> all;
  SegmentEvent buffer[8];
  float base[kJoints * 3];
  std::vector<float> xyz(naming.names.size() * 3);
  const auto mean = [&](int a, int b, int k) { return 0.5f * (base[3 * a + k] + base[3 * b + k]); };
  for (int f = 0; f < static_cast<int>(c.duration_s * 30.0); ++f) {
    const double t = f / 30.0;
    pose_at(c, t, base);
    for (std::size_t j = 0; j < naming.names.size(); ++j) {
      const int p = naming.point[j];
      for (int k = 0; k < 3; ++k) {
        xyz[3 * j + k] = p == 100 ? mean(9, 12, k) : p == 101 ? mean(3, 6, k) : p >= 0 ? base[3 * p + k]
                                                            : base[k] + 0.01f * static_cast<float>(j % 7);
      }
    }
    REQUIRE(seg.push(ctx, Span<const float>(xyz.data(), xyz.size()), t) == Status::kOk);
    for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) all.insert(all.end(), buffer, buffer + n);
  }
  REQUIRE(seg.finish(ctx) == Status::kOk);
  for (int n; (n = seg.poll(ctx, Span<SegmentEvent>(buffer))) > 0;) all.insert(all.end(), buffer, buffer + n);
  return all;
}

}  // namespace

TEST_CASE("live skeletons: positions only, under each source's naming, give the reference's events") {
  const Character c = make_character(21, 30.0);
  for (int i = 0; i < kSkeletonPresetCount; ++i) {
    const LiveNaming live = live_naming(SkeletonPreset(i));
    CAPTURE(live.source);
    const std::vector<SegmentEvent> got = run_naming(live, c);
    const std::vector<SegmentEvent> want = run_naming(reference_naming(live), c);
    REQUIRE(want.size() >= 3);
    check_motions(got);
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < got.size(); ++e) {
      CAPTURE(e);
      CHECK(same_event(got[e], want[e]));
    }
  }
}
