// FeatureBank: the catalogue, agreement with a direct per-range reference, known answers,
// padding, repair of bad frames, argument checks, no allocation in evaluate, and a benchmark
// (skipped by default; run with `runtime_tests -tc="feature bank benchmark*" --no-skip`).
#include "labanseg/runtime/feature_bank.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <new>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/features/feature_bank_reference.h"
#include "runtime/support/counting_allocator.h"
#include "test_data.h"

using namespace labanseg;
using labanseg::test::FeatureBankReference;

// evaluate() must not allocate: counted by the binary's allocator (counting_allocator.h).

namespace {

constexpr int kCount = 4456;

// A smooth random arm: every joint is a base pose plus three random sinusoids per axis
// (frequencies 0.2-2.5 Hz), the distal joint moving most. Body units, 30 Hz.
std::vector<LimbFrame> synthetic_track(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3f base[5] = {{-0.5f, 0.f, 0.f},
                         {-0.6f, -0.8f, 0.1f},
                         {-0.6f, -1.5f, 0.3f},
                         {0.f, 0.6f, 0.f},
                         {0.f, -1.5f, 0.f}};
  const double amplitude[5] = {0.05, 0.3, 0.6, 0.03, 0.02};
  double freq[5][3][3], phase[5][3][3], amp[5][3][3];
  for (int j = 0; j < 5; ++j)
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) {
        freq[j][a][k] = 0.2 + 2.3 * unit(rng);
        phase[j][a][k] = 6.283 * unit(rng);
        amp[j][a][k] = amplitude[j] * (0.3 + unit(rng));
      }
  std::vector<LimbFrame> track(static_cast<std::size_t>(frames));
  for (int t = 0; t < frames; ++t) {
    Vec3f p[5];
    for (int j = 0; j < 5; ++j) {
      float c[3];
      for (int a = 0; a < 3; ++a) {
        double v = 0;
        for (int k = 0; k < 3; ++k)
          v += amp[j][a][k] * std::sin(6.283 * freq[j][a][k] * t / 30.0 + phase[j][a][k]);
        c[a] = static_cast<float>(v);
      }
      p[j] = base[j] + Vec3f{c[0], c[1], c[2]};
    }
    track[static_cast<std::size_t>(t)] = LimbFrame{p[0], p[1], p[2], p[3], p[4]};
  }
  return track;
}

// A still arm whose distal joint follows `distal(t)` (t in frames).
template <typename F>
std::vector<LimbFrame> distal_track(int frames, F distal) {
  std::vector<LimbFrame> track;
  for (int t = 0; t < frames; ++t) {
    track.push_back(LimbFrame{
        {-0.5f, 0.f, 0.f}, {-0.6f, -0.8f, 0.1f}, distal(t), {0.f, 0.6f, 0.f}, {0.f, -1.5f, 0.f}});
  }
  return track;
}

std::vector<std::pair<int, int>> random_ranges(int frames, int pad, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::pair<int, int>> ranges;
  while (static_cast<int>(ranges.size()) < count) {
    const int first = std::uniform_int_distribution<int>(-pad, frames - 2 + pad)(rng);
    const int length = std::uniform_int_distribution<int>(2, 110)(rng);
    const int last = std::min(first + length - 1, frames - 1 + pad);
    if (last > first) ranges.emplace_back(first, last);
  }
  return ranges;
}

std::vector<float> features(const FeatureBank& bank, int first, int last) {
  std::vector<float> out(static_cast<std::size_t>(FeatureBank::feature_count()));
  REQUIRE(bank.evaluate(first, last, Span<float>(out)) == Status::kOk);
  return out;
}

float feature(const std::vector<float>& values, const char* name) {
  const int i = FeatureBank::find_feature(name);
  REQUIRE_MESSAGE(i >= 0, name);
  return values[static_cast<std::size_t>(i)];
}

}  // namespace

TEST_CASE("the feature bank lists 4,456 uniquely named features that round-trip by name") {
  REQUIRE(FeatureBank::feature_count() == kCount);
  std::set<std::string> names;
  int scans = 0;
  for (int i = 0; i < kCount; ++i) {
    const std::string name = FeatureBank::feature_name(i);
    names.insert(name);
    CHECK(FeatureBank::find_feature(name) == i);
    const FeatureSpec s = FeatureBank::feature_spec(i);
    const std::string joined =
        std::string(feature_point_name(s.point)) + "." + feature_signal_name(s.signal) + "." +
        feature_component_name(s.component) + "." + feature_weighting_name(s.weighting) + "." +
        feature_reduction_name(s.reduction);
    CHECK(joined == name);
    scans += FeatureBank::feature_scans_range(i) ? 1 : 0;
  }
  CHECK(names.size() == static_cast<std::size_t>(kCount));
  CHECK(scans == 16);
  CHECK(FeatureBank::feature_name(0) == "proximal.position.x.uniform.mean");
  CHECK(FeatureBank::find_feature("distal.velocity.magnitude.falling.mean") >= 0);
  CHECK(FeatureBank::find_feature("limb.distal_pelvis_distance.value.edges.min") == kCount - 1);
  CHECK(FeatureBank::find_feature("distal.velocity.magnitude.falling") == -1);
  CHECK(FeatureBank::find_feature("distal.velocity.magnitude.falling.mean.x") == -1);
  CHECK(FeatureBank::find_feature("wrist.velocity.magnitude.falling.mean") == -1);
  CHECK(FeatureBank::find_feature("") == -1);
  CHECK(FeatureBank::feature_name(kCount).empty());
  CHECK(FeatureBank::feature_name(-1).empty());
  CHECK_FALSE(FeatureBank::feature_scans_range(kCount));
}

TEST_CASE("docs/features.md states the count and names every part of the grid") {
  std::ifstream file(test::source_path("docs/features.md"));
  REQUIRE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  CHECK(doc.find("**4,456**") != std::string::npos);
  CHECK(doc.find("total                                                    = 4,456") !=
        std::string::npos);
  for (int i = 0; i < static_cast<int>(FeaturePoint::kCount); ++i) {
    const std::string name = feature_point_name(static_cast<FeaturePoint>(i));
    CHECK_MESSAGE(doc.find("`" + name + "`") != std::string::npos, name);
  }
  for (int i = 0; i < static_cast<int>(FeatureSignal::kCount); ++i) {
    const std::string name = feature_signal_name(static_cast<FeatureSignal>(i));
    CHECK_MESSAGE(doc.find(name) != std::string::npos, name);
  }
  for (int i = 0; i < static_cast<int>(FeatureWeighting::kCount); ++i) {
    const std::string name = feature_weighting_name(static_cast<FeatureWeighting>(i));
    CHECK_MESSAGE(doc.find("`" + name + "`") != std::string::npos, name);
  }
}

TEST_CASE("print the feature list" * doctest::skip()) {
  // The full list for docs and reviews: `runtime_tests -tc="print the feature list" --no-skip`.
  int printed = 0;
  for (int i = 0; i < FeatureBank::feature_count(); ++i) {
    std::printf("%d %s%s\n", i, FeatureBank::feature_name(i).c_str(),
                FeatureBank::feature_scans_range(i) ? "  (scans the range)" : "");
    ++printed;
  }
  CHECK(printed == kCount);
}

TEST_CASE("evaluate agrees with a direct per-range reference on a synthetic track") {
  const int frames = 180, pad = 6;
  const std::vector<LimbFrame> track = synthetic_track(frames, 7);
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), pad) == Status::kOk);
  CHECK(bank.frame_count() == frames);
  CHECK(bank.pad_frames() == pad);
  std::vector<std::pair<int, int>> ranges = random_ranges(frames, pad, 30, 11);
  // 2-5 frame ranges (window edge cases), ranges in and across the padding, the whole track.
  for (const auto& r : std::vector<std::pair<int, int>>{{0, 1},
                                                        {10, 12},
                                                        {20, 23},
                                                        {30, 34},
                                                        {-6, -5},
                                                        {-6, 10},
                                                        {170, 185},
                                                        {0, 179},
                                                        {-6, 185},
                                                        {3, 19}}) {
    ranges.push_back(r);
  }
  const FeatureBankReference ref(track);
  const test::ReferenceComparison cmp = test::compare_with_reference(bank, ref, ranges, 1e-4);
  MESSAGE("compared " << cmp.compared << " values, worst relative error " << cmp.worst_relative
                      << " (" << cmp.worst << ")");
  CHECK(cmp.compared == kCount * static_cast<int>(ranges.size()));
  CHECK_MESSAGE(cmp.failures == 0, cmp.failed);
}

TEST_CASE("evaluate_selected writes exactly the selected entries of evaluate") {
  const std::vector<LimbFrame> track = synthetic_track(120, 3);
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 5) == Status::kOk);
  std::vector<int> all(kCount);
  for (int i = 0; i < kCount; ++i) all[static_cast<std::size_t>(i)] = i;
  for (const auto& r : std::vector<std::pair<int, int>>{{-5, 40}, {10, 11}, {7, 99}, {60, 124}}) {
    const std::vector<float> full = features(bank, r.first, r.second);
    std::vector<float> picked(all.size());
    REQUIRE(bank.evaluate_selected(r.first, r.second, Span<const int>(all), Span<float>(picked)) ==
            Status::kOk);
    for (int i = 0; i < kCount; ++i) {
      const float a = full[static_cast<std::size_t>(i)], b = picked[static_cast<std::size_t>(i)];
      CHECK_MESSAGE(std::fabs(a - b) <= 1e-6f * std::max(1.f, std::fabs(a)),
                    FeatureBank::feature_name(i));
    }
    // An unordered subset with a repeat.
    const std::vector<int> some = {4455, 17, 531, 17, 2000, 0};
    std::vector<float> few(some.size());
    REQUIRE(bank.evaluate_selected(r.first, r.second, Span<const int>(some), Span<float>(few)) ==
            Status::kOk);
    for (std::size_t k = 0; k < some.size(); ++k) {
      CHECK(few[k] == doctest::Approx(full[static_cast<std::size_t>(some[k])]).epsilon(1e-6));
    }
  }
}

TEST_CASE("a straight constant-speed motion: speed is the constant, no curvature, no deviation") {
  const Vec3f start{-0.6f, -1.2f, 0.2f};
  const Vec3f velocity{0.6f, 0.3f, 0.9f};  // units per second
  const double speed = length(velocity);
  const auto track =
      distal_track(100, [&](int t) { return start + velocity * (static_cast<float>(t) / 30.f); });
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 0) == Status::kOk);
  const int first = 10, last = 70;  // away from the held ends
  const std::vector<float> f = features(bank, first, last);
  for (const char* w : {"uniform", "falling", "rising", "middle", "edges"}) {
    const std::string v = std::string("distal.velocity.magnitude.") + w;
    CHECK(feature(f, (v + ".mean").c_str()) == doctest::Approx(speed).epsilon(1e-4));
    CHECK(feature(f, (v + ".max").c_str()) == doctest::Approx(speed).epsilon(1e-4));
    CHECK(feature(f, (v + ".min").c_str()) == doctest::Approx(speed).epsilon(1e-4));
    CHECK(feature(f, (v + ".std").c_str()) < 1e-3 * speed);
    const std::string c = std::string("distal.curvature.value.") + w;
    CHECK(feature(f, (c + ".max").c_str()) < 1e-3);
    const std::string d = std::string("distal.path_deviation.squared.") + w;
    CHECK(feature(f, (d + ".mean").c_str()) < 1e-9);
    CHECK(feature(f, (std::string("distal.acceleration.magnitude.") + w + ".max").c_str()) < 1e-2);
  }
  CHECK(feature(f, "distal.path_deviation.value.uniform.max") < 1e-4);
  // The distance covered: max displacement = speed * duration = path length (sum of speed).
  const double covered = speed * (last - first) / 30.0;
  CHECK(feature(f, "distal.displacement.magnitude.uniform.max") ==
        doctest::Approx(covered).epsilon(1e-4));
  CHECK(feature(f, "distal.velocity.magnitude.uniform.sum") ==
        doctest::Approx(speed * (last - first + 1) / 30.0).epsilon(1e-4));
  CHECK(feature(f, "distal.kinetic.value.uniform.mean") ==
        doctest::Approx(speed * speed).epsilon(1e-4));
  CHECK(feature(f, "distal.velocity.x.uniform.mean") == doctest::Approx(velocity.x).epsilon(1e-4));
  // Mean displacement under uniform weights: halfway along.
  CHECK(feature(f, "distal.displacement.z.uniform.mean") ==
        doctest::Approx(velocity.z * (last - first) / 60.0).epsilon(1e-4));
  // The fixed joints do not move.
  CHECK(feature(f, "proximal.velocity.magnitude.uniform.max") == doctest::Approx(0.0));
}

TEST_CASE("a sudden motion weighs more at the start: falling > rising for speed") {
  // Fast at the start, decaying (time constant 6 frames), and the same motion reversed.
  const auto sudden = distal_track(90, [](int t) {
    const float u = 1.f - std::exp(-static_cast<float>(t) / 6.f);
    return Vec3f{-0.6f + 0.8f * u, -1.2f + 0.4f * u, 0.2f};
  });
  const auto late = distal_track(90, [](int t) {
    const float u = 1.f - std::exp(-static_cast<float>(89 - t) / 6.f);
    return Vec3f{-0.6f + 0.8f * u, -1.2f + 0.4f * u, 0.2f};
  });
  FeatureBank a, b;
  REQUIRE(a.prepare(Span<const LimbFrame>(sudden), 0) == Status::kOk);
  REQUIRE(b.prepare(Span<const LimbFrame>(late), 0) == Status::kOk);
  const std::vector<float> fa = features(a, 0, 89);
  const std::vector<float> fb = features(b, 0, 89);
  const char* falling = "distal.velocity.magnitude.falling.mean";
  const char* rising = "distal.velocity.magnitude.rising.mean";
  CHECK(feature(fa, falling) > 3.f * feature(fa, rising));
  CHECK(feature(fb, rising) > 3.f * feature(fb, falling));
  CHECK(feature(fa, "distal.velocity.magnitude.falling.max") >
        5.f * feature(fa, "distal.velocity.magnitude.rising.max"));
  CHECK(feature(fa, "distal.acceleration.magnitude.falling.mean") >
        feature(fa, "distal.acceleration.magnitude.rising.mean"));
  // Uniform statistics cannot tell the two apart (same speeds, reversed in time).
  CHECK(feature(fa, "distal.velocity.magnitude.uniform.mean") ==
        doctest::Approx(feature(fb, "distal.velocity.magnitude.uniform.mean")).epsilon(1e-3));
}

TEST_CASE("padding holds poses: a range into the pad equals the same range of a held track") {
  const int frames = 80, pad = 5;
  const std::vector<LimbFrame> track = synthetic_track(frames, 21);
  std::vector<LimbFrame> held;
  for (int t = 0; t < pad; ++t) held.push_back(track.front());
  held.insert(held.end(), track.begin(), track.end());
  for (int t = 0; t < pad; ++t) held.push_back(track.back());
  FeatureBank padded, explicit_hold;
  REQUIRE(padded.prepare(Span<const LimbFrame>(track), pad) == Status::kOk);
  REQUIRE(explicit_hold.prepare(Span<const LimbFrame>(held), 0) == Status::kOk);
  for (const auto& r : std::vector<std::pair<int, int>>{{-5, 30}, {-3, -1}, {50, 84}, {-5, 84}}) {
    const std::vector<float> a = features(padded, r.first, r.second);
    const std::vector<float> b = features(explicit_hold, r.first + pad, r.second + pad);
    for (int i = 0; i < kCount; ++i) {
      const float x = a[static_cast<std::size_t>(i)], y = b[static_cast<std::size_t>(i)];
      CHECK_MESSAGE(std::fabs(x - y) <= 1e-5f * std::max(1.f, std::fabs(y)),
                    FeatureBank::feature_name(i));
    }
  }
  // Deep inside the front pad the limb is still at the first pose.
  const std::vector<float> f = features(padded, -5, -3);
  CHECK(feature(f, "distal.position.y.uniform.mean") == doctest::Approx(track.front().distal.y));
  CHECK(feature(f, "distal.velocity.magnitude.uniform.max") == doctest::Approx(0.0));
  CHECK(feature(f, "distal.displacement.magnitude.uniform.max") == doctest::Approx(0.0));
}

TEST_CASE("non-finite or absurd frames are replaced by the previous valid frame") {
  const int frames = 60;
  std::vector<LimbFrame> track = synthetic_track(frames, 5);
  std::vector<LimbFrame> bad = track;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  bad[0].head.x = nan;     // leading: takes the first valid frame (1)
  bad[20].distal.y = nan;  // held from frame 19
  bad[21].middle.z = std::numeric_limits<float>::infinity();
  bad[40].pelvis.x = 3e7f;  // beyond 1e4 body units
  std::vector<LimbFrame> repaired = track;
  repaired[0] = track[1];
  repaired[20] = repaired[21] = track[19];
  repaired[40] = track[39];
  FeatureBank a, b;
  REQUIRE(a.prepare(Span<const LimbFrame>(bad), 3) == Status::kOk);
  REQUIRE(b.prepare(Span<const LimbFrame>(repaired), 3) == Status::kOk);
  for (const auto& r : std::vector<std::pair<int, int>>{{-3, 30}, {15, 45}, {0, 59}}) {
    const std::vector<float> x = features(a, r.first, r.second);
    const std::vector<float> y = features(b, r.first, r.second);
    for (int i = 0; i < kCount; ++i) {
      REQUIRE(std::isfinite(x[static_cast<std::size_t>(i)]));
      CHECK(x[static_cast<std::size_t>(i)] == y[static_cast<std::size_t>(i)]);
    }
  }
  // Nothing valid at all: refused, and the bank is left empty.
  std::vector<LimbFrame> all_bad(10);
  for (LimbFrame& f : all_bad) f.distal.x = nan;
  FeatureBank c;
  CHECK(c.prepare(Span<const LimbFrame>(all_bad), 2) == Status::kInvalidArgument);
  CHECK(c.frame_count() == 0);
  std::vector<float> out(kCount);
  CHECK(c.evaluate(0, 5, Span<float>(out)) == Status::kInvalidArgument);
}

TEST_CASE("bad arguments are refused without writing") {
  const std::vector<LimbFrame> track = synthetic_track(50, 9);
  FeatureBank bank;
  std::vector<float> out(kCount, 7.f);
  CHECK(bank.evaluate(0, 10, Span<float>(out)) == Status::kInvalidArgument);  // not prepared
  CHECK(bank.prepare(Span<const LimbFrame>(), 0) == Status::kInvalidArgument);
  CHECK(bank.prepare(Span<const LimbFrame>(track), -1) == Status::kInvalidArgument);
  CHECK(bank.prepare(Span<const LimbFrame>(track), FeatureBank::kMaxPadFrames + 1) ==
        Status::kInvalidArgument);
  std::vector<LimbFrame> long_track(FeatureBank::kMaxTrackFrames + 1, track[0]);
  CHECK(bank.prepare(Span<const LimbFrame>(long_track), 0) == Status::kInvalidArgument);
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 4) == Status::kOk);
  CHECK(bank.evaluate(-5, 10, Span<float>(out)) == Status::kInvalidArgument);  // beyond the pad
  CHECK(bank.evaluate(40, 54, Span<float>(out)) == Status::kInvalidArgument);
  CHECK(bank.evaluate(10, 10, Span<float>(out)) == Status::kInvalidArgument);  // one frame
  CHECK(bank.evaluate(10, 9, Span<float>(out)) == Status::kInvalidArgument);
  std::vector<float> short_out(kCount - 1);
  CHECK(bank.evaluate(0, 10, Span<float>(short_out)) == Status::kInvalidArgument);
  CHECK(std::all_of(out.begin(), out.end(), [](float v) { return v == 7.f; }));
  const int bad_index[] = {3, kCount};
  float two[2] = {7.f, 7.f};
  CHECK(bank.evaluate_selected(0, 10, Span<const int>(bad_index), Span<float>(two)) ==
        Status::kInvalidArgument);
  const int good_index[] = {3, 4};
  float one[1];
  CHECK(bank.evaluate_selected(0, 10, Span<const int>(good_index), Span<float>(one)) ==
        Status::kInvalidArgument);
  CHECK(two[0] == 7.f);
  CHECK(bank.evaluate(-4, 53, Span<float>(out)) == Status::kOk);  // the whole padded track
}

TEST_CASE("evaluate and evaluate_selected do not allocate") {
  const std::vector<LimbFrame> track = synthetic_track(200, 13);
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), 5) == Status::kOk);
  std::vector<float> out(kCount);
  const std::vector<int> picked = {1, 500, 531, 4000, 4455};
  std::vector<float> few(picked.size());
  const long before = test::allocation_count();
  for (int first = -5; first < 150; first += 7) {
    REQUIRE(bank.evaluate(first, first + 40, Span<float>(out)) == Status::kOk);
    REQUIRE(bank.evaluate_selected(first, first + 25, Span<const int>(picked), Span<float>(few)) ==
            Status::kOk);
  }
  CHECK(test::allocation_count() == before);
}

TEST_CASE("feature bank benchmark: every 20-100 frame range of a 25 s track" * doctest::skip()) {
  const int frames = 750, pad = 5;
  const std::vector<LimbFrame> track = synthetic_track(frames, 99);
  FeatureBank bank;
  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const auto p0 = clock::now();
  REQUIRE(bank.prepare(Span<const LimbFrame>(track), pad) == Status::kOk);
  const double prepare_ms = ms(p0, clock::now());
  std::vector<std::pair<int, int>> ranges;
  for (int first = 0; first < frames; ++first) {
    for (int len = 20; len <= 100 && first + len - 1 < frames; ++len)
      ranges.emplace_back(first, first + len - 1);
  }
  std::mt19937 rng(1);
  std::vector<int> all(kCount);
  for (int i = 0; i < kCount; ++i) all[static_cast<std::size_t>(i)] = i;
  std::shuffle(all.begin(), all.end(), rng);
  std::vector<int> selected(all.begin(), all.begin() + 300);
  std::sort(selected.begin(), selected.end());
  int scanning = 0;
  for (int i : selected) scanning += FeatureBank::feature_scans_range(i) ? 1 : 0;
  std::vector<float> out(kCount), few(selected.size());
  double checksum = 0;
  // Median of 3 runs, wall and process CPU time (the machine is shared: CPU time is the
  // steadier figure when other jobs compete for the cores).
  struct Timing {
    double wall_ms, cpu_ms;
  };
  auto median3 = [&](auto&& work) {
    double wall[3], cpu[3];
    for (int i = 0; i < 3; ++i) {
      const auto a = clock::now();
      const std::clock_t c0 = std::clock();
      work();
      cpu[i] = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      wall[i] = ms(a, clock::now());
    }
    std::sort(wall, wall + 3);
    std::sort(cpu, cpu + 3);
    return Timing{wall[1], cpu[1]};
  };
  const Timing all_t = median3([&] {
    for (const auto& r : ranges) {
      bank.evaluate(r.first, r.second, Span<float>(out));
      checksum += out[100];
    }
  });
  const Timing sel_t = median3([&] {
    for (const auto& r : ranges) {
      bank.evaluate_selected(r.first, r.second, Span<const int>(selected), Span<float>(few));
      checksum += few[7];
    }
  });
  CHECK(std::isfinite(checksum));
  std::printf("feature bank, %d frames (+%d pad), %zu ranges of 20-100 frames\n", frames, pad,
              ranges.size());
  std::printf("  prepare                           wall %8.2f ms\n", prepare_ms);
  const double n = static_cast<double>(ranges.size());
  std::printf(
      "  evaluate, all %d features       wall %8.1f ms  cpu %8.1f ms  (%.2f us/range cpu)\n",
      kCount, all_t.wall_ms, all_t.cpu_ms, 1000.0 * all_t.cpu_ms / n);
  std::printf(
      "  evaluate_selected, 300 features wall %8.1f ms  cpu %8.1f ms  (%.2f us/range cpu;"
      " %d of them scan the range)\n",
      sel_t.wall_ms, sel_t.cpu_ms, 1000.0 * sel_t.cpu_ms / n, scanning);
}
