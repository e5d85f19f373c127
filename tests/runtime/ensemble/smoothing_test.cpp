// smoothing.h, the smoothing and local minima the offline segmentation and the stream share: the
// kernel's shape, the renormalised ends, NaN handling, the double and float builds agreeing, the
// ring-buffer form giving the span form's bits, and local minima on hand-made signals with flat
// bottoms, shelves, NaN and edges (known answers), fed whole or one sample at a time.
#include "labanseg/runtime/smoothing.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace labanseg;

TEST_CASE("the kernel is exp(-k^2 / 2 sigma^2) out to ceil(3 sigma); sigma <= 0 is one weight") {
  CHECK(gaussian_radius(2.0) == 6);
  CHECK(gaussian_radius(1.5f) == 5);
  CHECK(gaussian_radius(0.0) == 0);
  CHECK(gaussian_radius(-1.0) == 0);
  std::vector<double> kernel(13);
  gaussian_kernel<double>(2.0, Span<double>(kernel));
  CHECK(kernel[6] == 1.0);
  CHECK(kernel[5] == doctest::Approx(std::exp(-1.0 / 8.0)));
  CHECK(kernel[0] == doctest::Approx(std::exp(-36.0 / 8.0)));
  CHECK(kernel[0] == kernel[12]);
  std::vector<float> one(1, 0.f);
  gaussian_kernel<float>(0.0f, Span<float>(one));
  CHECK(one[0] == 1.f);
  std::vector<double> wrong(4, -1.0);  // not 2 radius + 1: left alone
  gaussian_kernel<double>(2.0, Span<double>(wrong));
  CHECK(wrong[0] == -1.0);
}

TEST_CASE("smoothing keeps a constant, renormalises at the ends, copies for sigma 0") {
  std::vector<double> ramp(40), out(40);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.25 * static_cast<double>(i);
  gaussian_smooth<double>(Span<const double>(ramp), 0.0, Span<double>(out));
  CHECK(out == ramp);  // sigma 0: bit for bit
  gaussian_smooth<double>(Span<const double>(ramp), 2.0, Span<double>(out));
  // A symmetric kernel keeps a straight line inside; at the ends the missing side pulls the
  // value towards the inside of the ramp.
  CHECK(out[20] == doctest::Approx(ramp[20]));
  CHECK(out[0] > ramp[0]);
  CHECK(out[39] < ramp[39]);
  const std::vector<double> flat(10, 3.5);
  std::vector<double> flat_out(10);
  gaussian_smooth<double>(Span<const double>(flat), 1.0, Span<double>(flat_out));
  for (double v : flat_out) CHECK(v == doctest::Approx(3.5));
}

TEST_CASE("float and double smoothing agree; the ring-buffer form gives the span form's bits") {
  std::vector<double> d(64);
  std::vector<float> f(64);
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = std::sin(0.3 * static_cast<double>(i)) + 0.01 * static_cast<double>(i % 7);
    f[i] = static_cast<float>(d[i]);
  }
  std::vector<double> d_out(64), by_sample(64);
  std::vector<float> f_out(64);
  gaussian_smooth<double>(Span<const double>(d), 1.5, Span<double>(d_out));
  gaussian_smooth<float>(Span<const float>(f), 1.5f, Span<float>(f_out));
  for (std::size_t i = 0; i < d.size(); ++i) CHECK(f_out[i] == doctest::Approx(d_out[i]).epsilon(1e-5));
  std::vector<double> kernel(static_cast<std::size_t>(2 * gaussian_radius(1.5) + 1));
  gaussian_kernel<double>(1.5, Span<double>(kernel));
  for (long long i = 0; i < 64; ++i) {
    by_sample[static_cast<std::size_t>(i)] = gaussian_smooth_at<double>(
        [&d](long long j) { return d[static_cast<std::size_t>(j)]; }, i, 64,
        Span<const double>(kernel));
  }
  CHECK(by_sample == d_out);
}

TEST_CASE("NaN samples stay NaN and are skipped by their neighbours") {
  std::vector<float> in(20, 2.f), out(20);
  in[5] = std::nanf("");
  gaussian_smooth<float>(Span<const float>(in), 2.f, Span<float>(out));
  CHECK(std::isnan(out[5]));
  CHECK(out[4] == doctest::Approx(2.f));
  CHECK(std::isnan(gaussian_smooth_at<float>(Span<const float>(in), 20, Span<const float>(out))));
}

TEST_CASE("local minima: a flat bottom counts once, a shelf on the way down does not") {
  //                            0    1    2    3    4    5    6    7    8    9   10   11
  const std::vector<double> s = {5.0, 4.0, 2.0, 2.0, 3.0, 3.0, 1.0, 6.0, 6.0, 5.0, 5.0, 4.0};
  // 2 (flat bottom 2-3, then higher), 6; not 4 (not lower than 3), not 9 (5, 5 then lower: a
  // shelf), not 11 (the last sample).
  CHECK(local_minima(Span<const double>(s)) == std::vector<int>{2, 6});
  // The first sample is never a minimum, nor a bottom the signal ends on.
  CHECK(local_minima(Span<const double>(std::vector<double>{1.0, 2.0, 3.0})).empty());
  CHECK(local_minima(Span<const double>(std::vector<double>{3.0, 2.0, 1.0, 1.0})).empty());
  // NaN is neither lower nor higher: a NaN after a candidate ends it without a minimum.
  const std::vector<double> gap = {3.0, 1.0, std::nan(""), 2.0, 1.0, 4.0};
  CHECK(local_minima(Span<const double>(gap)) == std::vector<int>{4});
}

TEST_CASE("the tracker fed one sample at a time confirms each minimum at its first higher sample") {
  const std::vector<double> s = {5.0, 4.0, 2.0, 2.0, 3.0, 3.0, 1.0, 6.0};
  LocalMinimaTracker tracker;
  std::vector<long long> confirmed_at(s.size(), -1);
  for (std::size_t i = 0; i < s.size(); ++i) {
    confirmed_at[i] = tracker.push(static_cast<long long>(i), s[i]);
    if (i == 3) {  // waiting on the flat bottom: frames before 2 are decided
      CHECK(tracker.has_candidate());
      CHECK(tracker.candidate() == 2);
    }
  }
  CHECK(confirmed_at == std::vector<long long>{-1, -1, -1, -1, 2, -1, -1, 6});
  CHECK_FALSE(tracker.has_candidate());
}
