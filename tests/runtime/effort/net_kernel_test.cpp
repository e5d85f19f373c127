// The Effort nets' kernel (runtime/src/effort/net_kernel.h): its exponential against std::exp, a batch
// against single vectors bit for bit, and the kernel against the model's reference forward pass,
// on the shipped model (K_f = 160-200 inputs: the vector lanes and the tails both run).
#include "effort/net_kernel.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include "labanseg/runtime/effort_model.h"
#include "test_data.h"

using namespace labanseg;

namespace {

EffortModel shipped_model() {
  std::ifstream in(test::source_path("assets/models/effort.lsm"), std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EffortModel m;
  REQUIRE(EffortModel::load(Span<const std::uint8_t>(bytes.data(), bytes.size()), m) == Status::kOk);
  return m;
}

// Deterministic values in [-2, 2).
float value(std::uint32_t& state) {
  state = state * 1664525u + 1013904223u;
  return static_cast<float>(state >> 8) / 16777216.f * 4.f - 2.f;
}

// Vector x (the model's U inputs) in the expanded layout: each factor's inputs in turn.
std::vector<float> expanded(const EffortModel& m, const std::vector<float>& x) {
  std::vector<float> out;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    for (std::int32_t q : m.factor_inputs(static_cast<EffortFactor>(f))) out.push_back(x[static_cast<std::size_t>(q)]);
  }
  return out;
}

}  // namespace

TEST_CASE("the kernel's exponential is within 3 ulp of std::exp and never NaN or infinite") {
  double worst = 0.0;
  for (float x = -87.f; x <= 87.f; x += 0.00173f) {
    const double exact = std::exp(static_cast<double>(x));
    const double relative = std::abs(static_cast<double>(detail::net_exp(x)) - exact) / exact;
    worst = std::max(worst, relative);
  }
  MESSAGE("largest relative error of net_exp over [-87, 87]: " << worst);
  CHECK(worst < 3.0 * std::numeric_limits<float>::epsilon());
  CHECK(detail::net_exp(0.f) == 1.f);
  // Beyond the clamp the value saturates; a NaN becomes the lower bound, never a NaN output.
  CHECK(detail::net_exp(1000.f) == detail::net_exp(87.f));
  CHECK(detail::net_exp(-1000.f) == detail::net_exp(-87.f));
  CHECK(std::isfinite(detail::net_exp(std::numeric_limits<float>::quiet_NaN())));
}

TEST_CASE("a batch of vectors gives each the bits it gets alone, within 1e-5 of the reference nets") {
  const EffortModel m = shipped_model();
  const int u = m.input_count();
  std::uint32_t state = 5;
  std::vector<std::vector<float>> inputs(detail::kNetBatch), rows;
  for (std::vector<float>& x : inputs) {
    for (int q = 0; q < u; ++q) x.push_back(value(state));
    rows.push_back(expanded(m, x));
  }
  std::vector<float> scratch(detail::net_scratch_size(m)), reference_scratch(m.scratch_size(1));
  for (int shift : {0, m.unshifted_index(), m.shift_count() - 1}) {
    const float* x[detail::kNetBatch];
    std::vector<float> batch(static_cast<std::size_t>(detail::kNetBatch) * kEffortOutputCount);
    float* out[detail::kNetBatch];
    for (int c = 0; c < detail::kNetBatch; ++c) {
      x[c] = rows[static_cast<std::size_t>(c)].data();
      out[c] = batch.data() + c * kEffortOutputCount;
    }
    detail::classify_batch(m, shift, x, detail::kNetBatch, out, scratch.data());
    for (int c = 0; c < detail::kNetBatch; ++c) {
      float alone[kEffortOutputCount];
      float* alone_out[1] = {alone};
      detail::classify_batch(m, shift, &x[c], 1, alone_out, scratch.data());
      float reference[kEffortOutputCount];
      REQUIRE(m.evaluate(shift, Span<const float>(inputs[static_cast<std::size_t>(c)]), Span<float>(reference),
                         Span<float>(reference_scratch)) == Status::kOk);
      for (int e = 0; e < kEffortOutputCount; ++e) {
        CHECK(std::memcmp(&alone[e], out[c] + e, sizeof(float)) == 0);
        CHECK(alone[e] == doctest::Approx(reference[e]).epsilon(1e-5));
      }
    }
  }
}

TEST_CASE("every build of the kernel this machine has gives the same bits as the scalar one") {
  const EffortModel m = shipped_model();
  const int u = m.input_count();
  std::uint32_t state = 11;
  std::vector<std::vector<float>> rows(detail::kNetBatch);
  for (std::vector<float>& r : rows) {
    std::vector<float> x;
    for (int q = 0; q < u; ++q) x.push_back(value(state));
    r = expanded(m, x);
  }
  const float* x[detail::kNetBatch];
  for (int c = 0; c < detail::kNetBatch; ++c) x[c] = rows[static_cast<std::size_t>(c)].data();
  std::vector<float> scratch(detail::net_scratch_size(m));
  auto outputs = [&](detail::NetIsa isa, int shift, int count, std::vector<float>& got) {
    got.assign(static_cast<std::size_t>(count) * kEffortOutputCount, 0.f);
    float* out[detail::kNetBatch];
    for (int c = 0; c < count; ++c) out[c] = got.data() + c * kEffortOutputCount;
    return detail::classify_batch_with(isa, m, shift, x, count, out, scratch.data());
  };
  int builds = 0;
  for (detail::NetIsa isa : {detail::NetIsa::kSse2, detail::NetIsa::kAvx2, detail::NetIsa::kAvx512}) {
    for (int shift = 0; shift < m.shift_count(); shift += 7) {
      for (int count : {1, 3, detail::kNetBatch}) {
        std::vector<float> scalar, vector;
        REQUIRE(outputs(detail::NetIsa::kScalar, shift, count, scalar));
        if (!outputs(isa, shift, count, vector)) continue;
        ++builds;
        CHECK(std::memcmp(scalar.data(), vector.data(), scalar.size() * sizeof(float)) == 0);
      }
    }
  }
  MESSAGE(builds << " (build, shift, batch) combinations compared with the scalar build");
  CHECK(builds > 0);
}
