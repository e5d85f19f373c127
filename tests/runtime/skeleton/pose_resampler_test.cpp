#include "labanseg/runtime/pose_resampler.h"

#include <doctest/doctest.h>

#include <vector>

using namespace labanseg;

namespace {
RolePose pose_at(double t) {
  RolePose p;
  for (int r = 0; r < kRoleCount; ++r) p.p[r] = Vec3f{float(t), float(2 * t + r), 0.f};
  return p;
}

std::vector<RolePose> resample(double in_fps, int frames) {
  PoseResampler resampler;
  std::vector<RolePose> out, ticks(8);
  for (int f = 0; f < frames; ++f) {
    const int n = resampler.push(f / in_fps, pose_at(f / in_fps), Span<RolePose>(ticks));
    REQUIRE(n >= 0);
    out.insert(out.end(), ticks.begin(), ticks.begin() + n);
  }
  return out;
}
}  // namespace

TEST_CASE("120 Hz to 30 Hz keeps every fourth frame; linear motion stays exact") {
  const std::vector<RolePose> out = resample(120.0, 4579);
  CHECK(int(out.size()) == resampled_frame_count(4579, 120.0));
  CHECK(out.size() == 1145);
  for (std::size_t k = 0; k < out.size(); k += 97) {
    CHECK(out[k].p[0].x == doctest::Approx(double(k) / 30.0).epsilon(1e-5));
    CHECK(out[k].p[3].y == doctest::Approx(2.0 * double(k) / 30.0 + 3).epsilon(1e-5));
  }
}

TEST_CASE("odd rates interpolate between neighbours") {
  for (double fps : {24.0, 60.0, 90.0, 100.0, 29.97}) {
    const std::vector<RolePose> out = resample(fps, 200);
    CHECK(int(out.size()) == resampled_frame_count(200, fps));
    for (std::size_t k = 0; k < out.size(); ++k) {
      CHECK(out[k].p[0].x == doctest::Approx(double(k) / 30.0).epsilon(1e-4));
    }
  }
}

TEST_CASE("repeated, backwards and non-finite timestamps are refused, not interpolated") {
  PoseResampler resampler;
  std::vector<RolePose> ticks(8);
  CHECK(resampler.push(0.0, pose_at(0), Span<RolePose>(ticks)) == 1);
  CHECK(resampler.push(0.0, pose_at(0), Span<RolePose>(ticks)) == -1);
  CHECK(resampler.push(-1.0, pose_at(0), Span<RolePose>(ticks)) == -1);
  CHECK(resampler.push(NAN, pose_at(0), Span<RolePose>(ticks)) == -1);
  CHECK(resampler.push(0.1, pose_at(0.1), Span<RolePose>(ticks)) == 3);  // ticks 1/30, 2/30, 3/30
  // A too-small output span never overflows: surplus ticks are skipped.
  CHECK(resampler.push(1.0, pose_at(1.0), Span<RolePose>(ticks.data(), 2)) == 2);
  CHECK(resampler.ticks_emitted() == 31);
}
