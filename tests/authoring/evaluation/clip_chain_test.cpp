// Clip chains (clip_chain.h): on three real perform-effort clips the frame count is the sum of
// the parts, transitions and holds; every truth span reproduces its clip's poses (non-root
// joints exactly, the root up to one rigid turn about Y); each clip starts where the previous
// ended, facing the same way; the result is deterministic per seed and survives the BVH writer.
// The 60 fps clip is resampled (or refused), a clip of another skeleton is a one-line error
// naming it, and a synthetic two-clip chain has the known transition poses.
#include "labanseg/authoring/evaluation/clip_chain.h"

#include <doctest/doctest.h>

#include <cmath>

#include "labanseg/authoring/io/bvh_loader.h"
#include "labanseg/authoring/io/bvh_writer.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "test_data.h"

using namespace labanseg;

namespace {

constexpr double kPi = 3.14159265358979323846;

double yaw(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.y(), q.w());
}

// A two-joint take at 30 fps whose child joint turns about Z from `from` to `to` radians.
Take bend_take(const std::string& name, int frames, double from, double to, double root_yaw) {
  Take take;
  take.source = name;
  take.fps = 30.0;
  take.frame_count = frames;
  take.skeleton.joints.push_back(Joint{"Hips", -1, {}, {}, {}});
  take.skeleton.joints.push_back(Joint{"Arm", 0, Eigen::Vector3d(0.0, 0.5, 0.0), {}, {}});
  for (int f = 0; f < frames; ++f) {
    const double a = from + (to - from) * f / std::max(1, frames - 1);
    take.local.push_back(
        LocalTransform{Eigen::Vector3d(0.1 * f, 1.0, 0.0),
                       Eigen::Quaterniond(Eigen::AngleAxisd(root_yaw, Eigen::Vector3d::UnitY()))});
    take.local.push_back(
        LocalTransform{Eigen::Vector3d(0.0, 0.5, 0.0),
                       Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()))});
  }
  return take;
}

const char* const kClips[] = {"perform-effort/Picking_0_0_0_0.bvh",
                              "perform-effort/waving_1_1_1_0.bvh",
                              "perform-effort/throwing_-1_0_1_1.bvh"};

std::vector<Take> load_three() {
  std::vector<Take> clips;
  for (const char* c : kClips) clips.push_back(load_take(test::data_path(c)));
  return clips;
}

// Checks that chain frames [c.start_frame, c.end_frame] reproduce `clip` (within `tol`
// radians / metres): non-root joints equal, root rotated by c.heading_turn about Y.
void check_span_reproduces(const Take& chain, const ChainedClip& c, const Take& clip, double tol) {
  REQUIRE(c.end_frame - c.start_frame + 1 == clip.frame_count);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(c.heading_turn, Eigen::Vector3d::UnitY()));
  double worst_rotation = 0.0, worst_root_move = 0.0;
  const Eigen::Vector3d clip0 = clip.local_at(0, 0).translation;
  const Eigen::Vector3d chain0 = chain.local_at(c.start_frame, 0).translation;
  for (int f = 0; f < clip.frame_count; ++f) {
    for (int j = 0; j < clip.skeleton.joint_count(); ++j) {
      const LocalTransform& a = clip.local_at(f, j);
      const LocalTransform& b = chain.local_at(c.start_frame + f, j);
      const Eigen::Quaterniond expected = j == 0 ? turn * a.rotation : a.rotation;
      worst_rotation = std::max(worst_rotation, expected.angularDistance(b.rotation));
    }
    // The root path is the clip's, turned about Y: displacement from the span's first frame.
    const Eigen::Vector3d want = turn * (clip.local_at(f, 0).translation - clip0);
    const Eigen::Vector3d got = chain.local_at(c.start_frame + f, 0).translation - chain0;
    worst_root_move = std::max(worst_root_move, (want - got).norm());
  }
  CHECK(worst_rotation < tol);
  CHECK(worst_root_move < tol);
}

}  // namespace

TEST_CASE("clip chain: synthetic clips give the documented layout and transition poses") {
  const Take a = bend_take("a.bvh", 10, 0.0, 1.0, 0.0);
  const Take b = bend_take("b_2.bvh", 8, -1.0, 0.5, kPi / 2);
  ClipChainOptions options;
  options.transition_s = 0.1;                     // 3 frames at 30 fps
  options.min_hold_s = options.max_hold_s = 0.2;  // 6 frames each
  const ClipChain chain = chain_clips({a, b}, options);
  REQUIRE(chain.transition_frames == 3);
  REQUIRE(chain.hold_frames == std::vector<int>{6, 6, 6});
  CHECK(chain.take.frame_count == 6 + 10 + 6 + 3 + 8 + 6);
  REQUIRE(chain.clips.size() == 2);
  CHECK(chain.clips[0].start_frame == 6);
  CHECK(chain.clips[0].end_frame == 15);
  CHECK(chain.clips[1].start_frame == 25);
  CHECK(chain.clips[1].end_frame == 32);
  CHECK(chain.clips[0].label == "a");
  CHECK(chain.clips[1].label == "b");
  // b faced +90 deg, a 0 deg: b is turned by -90 deg and starts at a's last root position.
  CHECK(chain.clips[1].heading_turn == doctest::Approx(-kPi / 2));
  const Eigen::Vector3d a_end = chain.take.local_at(15, 0).translation;
  const Eigen::Vector3d b_start = chain.take.local_at(25, 0).translation;
  CHECK((a_end - Eigen::Vector3d(0.9, 1.0, 0.0)).norm() < 1e-12);
  CHECK((b_start - a_end).norm() < 1e-12);
  CHECK(std::abs(yaw(chain.take.local_at(25, 0).rotation)) < 1e-12);
  // b moves +x in its own frame, facing +90 deg; turned by -90 deg it moves along +z.
  const Eigen::Vector3d b_step = chain.take.local_at(26, 0).translation - b_start;
  CHECK((b_step - Eigen::Vector3d(0.0, 0.0, 0.1)).norm() < 1e-12);
  // Holds repeat the end poses; the middle transition frame (t = 0.5, smoothstep 0.5) is the
  // halfway slerp of the arm from +1 rad (a's last) to -1 rad (b's first): 0 rad.
  for (int f = 16; f < 22; ++f)
    CHECK(chain.take.local_at(f, 1).rotation.angularDistance(chain.take.local_at(15, 1).rotation) <
          1e-12);
  for (int f = 0; f < 6; ++f)
    CHECK(chain.take.local_at(f, 1).rotation.angularDistance(chain.take.local_at(6, 1).rotation) <
          1e-12);
  CHECK(chain.take.local_at(23, 1).rotation.angularDistance(Eigen::Quaterniond::Identity()) <
        1e-12);
  // The first transition frame (t = 0.25, smoothstep 0.15625) is 1 - 2 * 0.15625 rad.
  const Eigen::AngleAxisd first(chain.take.local_at(22, 1).rotation);
  CHECK(first.angle() * first.axis().z() == doctest::Approx(1.0 - 2.0 * 0.15625));
  // Truth spans are the clip spans.
  const std::vector<TruthSpan> truth = chain.truth();
  REQUIRE(truth.size() == 2);
  CHECK(truth[1].start_frame == 25);
  CHECK(truth[1].end_frame == 32);
  CHECK(truth[1].label == "b");
}

TEST_CASE("clip chain: option and skeleton errors are one line naming the clip") {
  const Take a = bend_take("a.bvh", 10, 0.0, 1.0, 0.0);
  Take other = bend_take("other.bvh", 10, 0.0, 1.0, 0.0);
  other.skeleton.joints[1].name = "Leg";
  try {
    chain_clips({a, other}, {});
    FAIL("expected an error");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("other.bvh: skeleton differs from a.bvh") == 0);
    CHECK(what.find("'Leg'") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  Take moved = bend_take("moved.bvh", 10, 0.0, 1.0, 0.0);
  moved.skeleton.joints[1].rest_translation.y() = 0.6;
  CHECK_THROWS_WITH_AS(chain_clips({a, moved}, {}),
                       doctest::Contains("moved.bvh: skeleton differs"), InputError);
  // Joints whose translation the position channels animate, and End Sites, may differ in rest
  // offset (captures of one performer do: the Bandai-Namco Hips and Head_end); others may not.
  Take animated_a = bend_take("animated_a.bvh", 10, 0.0, 1.0, 0.0);
  Take animated_b = bend_take("animated_b.bvh", 10, 0.0, 1.0, 0.0);
  for (Take* t : {&animated_a, &animated_b}) {
    t->skeleton.joints[1].channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    t->skeleton.joints.push_back(Joint{"Arm_end", 1, Eigen::Vector3d(0.0, 0.1, 0.0), {}, {}});
    std::vector<LocalTransform> local;
    for (int f = 0; f < t->frame_count; ++f) {
      local.push_back(t->local[static_cast<std::size_t>(2 * f)]);
      local.push_back(t->local[static_cast<std::size_t>(2 * f + 1)]);
      local.push_back(LocalTransform{Eigen::Vector3d(0.0, 0.1, 0.0), Eigen::Quaterniond::Identity()});
    }
    t->local = local;
  }
  animated_b.skeleton.joints[1].rest_translation.y() = 0.6;
  animated_b.skeleton.joints[2].rest_translation.y() = 0.0;
  const ClipChain relaxed = chain_clips({animated_a, animated_b}, {});
  CHECK(relaxed.take.skeleton.joints[2].rest_translation.y() == doctest::Approx(0.1));  // the first clip's
  CHECK(relaxed.clips.size() == 2);
  ClipChainOptions bad;
  bad.min_hold_s = 2.0;
  bad.max_hold_s = 1.0;
  CHECK_THROWS_AS(chain_clips({a}, bad), InputError);
  bad = {};
  bad.transition_s = -0.1;
  CHECK_THROWS_AS(chain_clips({a}, bad), InputError);
  CHECK_THROWS_AS(chain_clips({}, {}), InputError);
  Take fast = bend_take("fast.bvh", 20, 0.0, 1.0, 0.0);
  fast.fps = 60.0;
  ClipChainOptions strict;
  strict.resample = false;
  CHECK_THROWS_WITH_AS(chain_clips({a, fast}, strict), doctest::Contains("fast.bvh: clip is at 60"),
                       InputError);
}

TEST_CASE("clip chain: resample_take keeps duration and interpolates") {
  Take fast = bend_take("fast.bvh", 21, 0.0, 1.0, 0.0);  // 20 steps of 0.05 rad at 60 fps
  fast.fps = 60.0;
  const Take slow = resample_take(fast, 30.0);
  CHECK(slow.fps == 30.0);
  CHECK(slow.frame_count == 11);
  for (int k = 0; k < slow.frame_count; ++k) {
    const Eigen::AngleAxisd r(slow.local_at(k, 1).rotation);
    CHECK(r.angle() * r.axis().z() == doctest::Approx(0.1 * k));
    CHECK(slow.local_at(k, 0).translation.x() == doctest::Approx(0.2 * k));
  }
  CHECK_THROWS_AS(resample_take(fast, 0.0), InputError);
}

TEST_CASE("clip chain: three real perform-effort clips") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::vector<Take> clips = load_three();
  ClipChainOptions options;
  options.seed = 7;
  const ClipChain chain = chain_clips(clips, options);

  int parts = 0, holds = 0;
  for (const Take& c : clips) parts += c.frame_count;
  for (int h : chain.hold_frames) holds += h;
  REQUIRE(chain.hold_frames.size() == 4);
  CHECK(chain.transition_frames == 15);
  CHECK(chain.take.frame_count == parts + 2 * chain.transition_frames + holds);
  for (int h : chain.hold_frames) {
    CHECK(h >= 9);  // 0.3 s .. 1.5 s at 30 fps
    CHECK(h <= 45);
  }
  CHECK(chain.take.fps == 30.0);

  REQUIRE(chain.clips.size() == 3);
  CHECK(chain.clips[0].label == "Picking");
  CHECK(chain.clips[1].label == "waving");
  CHECK(chain.clips[2].label == "throwing");
  for (std::size_t i = 0; i < 3; ++i)
    check_span_reproduces(chain.take, chain.clips[i], clips[i], 1e-9);
  for (std::size_t i = 1; i < 3; ++i) {
    // Each clip starts where the previous ended (horizontally), facing the same way.
    const LocalTransform& end = chain.take.local_at(chain.clips[i - 1].end_frame, 0);
    const LocalTransform& start = chain.take.local_at(chain.clips[i].start_frame, 0);
    CHECK(std::hypot(end.translation.x() - start.translation.x(),
                     end.translation.z() - start.translation.z()) < 1e-9);
    CHECK(std::remainder(yaw(end.rotation) - yaw(start.rotation), 2 * kPi) ==
          doctest::Approx(0.0).epsilon(1e-9));
  }

  // Deterministic per seed; another seed draws other holds.
  const ClipChain again = chain_clips(clips, options);
  CHECK(again.hold_frames == chain.hold_frames);
  REQUIRE(again.take.local.size() == chain.take.local.size());
  bool identical = true;
  for (std::size_t k = 0; k < chain.take.local.size(); ++k)
    identical = identical &&
                again.take.local[k].rotation.coeffs() == chain.take.local[k].rotation.coeffs() &&
                again.take.local[k].translation == chain.take.local[k].translation;
  CHECK(identical);
  options.seed = 8;
  CHECK(chain_clips(clips, options).hold_frames != chain.hold_frames);

  // Written as BVH and as truth CSV, read back: the spans still reproduce the clips.
  const std::string dir = test::scratch_dir("clip_chain");
  write_bvh(chain.take, dir + "/chain.bvh");
  write_truth_csv(dir + "/chain.csv", chain.truth());
  const Take back = load_bvh(dir + "/chain.bvh");
  const std::vector<TruthSpan> truth = read_truth_csv(dir + "/chain.csv", back.fps);
  REQUIRE(back.frame_count == chain.take.frame_count);
  REQUIRE(truth.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(truth[i].start_frame == chain.clips[i].start_frame);
    CHECK(truth[i].end_frame == chain.clips[i].end_frame);
    CHECK(truth[i].label == chain.clips[i].label);
    check_span_reproduces(back, chain.clips[i], clips[i], 1e-5);
  }
}

TEST_CASE("clip chain: the 60 fps perform-effort clip is resampled to the first clip's rate") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take slow = load_take(test::data_path("perform-effort/waving_0_1_1_1.bvh"));
  const Take fast = load_take(test::data_path("perform-effort/Pointing_0_0_0_0.bvh"));
  REQUIRE(fast.fps == 60.0);
  const ClipChain chain = chain_clips({slow, fast}, {});
  const Take resampled = resample_take(fast, 30.0);
  CHECK(resampled.frame_count == (fast.frame_count - 1) / 2 + 1);
  CHECK(chain.clips[1].frames == resampled.frame_count);
  CHECK(chain.clips[1].source_fps == 60.0);
  check_span_reproduces(chain.take, chain.clips[1], resampled, 1e-9);
  ClipChainOptions strict;
  strict.resample = false;
  CHECK_THROWS_WITH_AS(chain_clips({slow, fast}, strict), doctest::Contains("Pointing_0_0_0_0.bvh"),
                       InputError);
  // A take of another skeleton (the synthetic sample) is refused, naming it.
  const Take sample = load_take(test::source_path("assets/takes/sample.bvh"));
  CHECK_THROWS_WITH_AS(chain_clips({slow, sample}, {}),
                       doctest::Contains("sample.bvh: skeleton differs"), InputError);
}

TEST_CASE("clip chain: a clip's label is the first part of its name without a digit") {
  CHECK(clip_label("perform-effort/Picking_-1_0_1_1.bvh") == "Picking");
  CHECK(clip_label("bandai1/dataset-1_bow_normal_001.bvh") == "bow");
  CHECK(clip_label("bandai1/dataset-1_not-confident_001.bvh") == "not-confident");
  CHECK(clip_label("cmu86/86_01.bvh") == "86");
  CHECK(clip_label("take.bvh") == "take");
  CHECK(clip_label("_x1.bvh") == "_x1");
}
