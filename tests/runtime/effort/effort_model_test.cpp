// The runtime Effort model: the documented file format (an encoder written here from the
// format comment in effort_model.h, independent of the authoring writer), evaluation against a
// naive reference, the batched form, refusal of corrupt and wrong-version blobs, the frozen v1
// fixture, and the standardiser.
#include "labanseg/runtime/effort_model.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "labanseg/runtime/feature_bank.h"
#include "test_data.h"

using namespace labanseg;

namespace {

struct TinyNet {
  std::vector<float> w1, b1, w2, b2;
};
struct TinyModel {
  int bank_count = 10;
  std::uint64_t signature = 0x1234;
  int max_shift = 1;
  std::uint32_t standardization = 1;
  std::string description = "tiny test model";
  std::vector<std::int32_t> inputs = {1, 3, 4, 6, 8, 9};
  std::vector<float> mean = {0.5f, -1.f, 2.f, 0.f, 0.25f, 3.f};
  std::vector<float> std = {1.f, 2.f, 0.5f, 1.f, 4.f, 1.5f};
  std::vector<std::int32_t> factor_inputs[4] = {
      {0, 2, 5}, {1, 2, 3, 4}, {5, 0}, {0, 1, 2, 3, 4, 5}};
  int hidden[4] = {2, 3, 4, 2};
  std::vector<TinyNet> nets[4];
};

// Deterministic weights in [-1.5, 1.5).
float weight(std::uint32_t& state) {
  state = state * 1664525u + 1013904223u;
  return static_cast<float>(state >> 8) / 16777216.f * 3.f - 1.5f;
}

TinyModel tiny_model() {
  TinyModel m;
  std::uint32_t state = 7;
  const int shifts = effort_shift_count(m.max_shift);
  for (int f = 0; f < 4; ++f) {
    const std::size_t k = m.factor_inputs[f].size(), h = static_cast<std::size_t>(m.hidden[f]);
    for (int s = 0; s < shifts; ++s) {
      TinyNet n;
      for (std::size_t i = 0; i < h * k; ++i) n.w1.push_back(weight(state));
      for (std::size_t i = 0; i < h; ++i) n.b1.push_back(weight(state));
      for (std::size_t i = 0; i < 3 * h; ++i) n.w2.push_back(weight(state));
      for (std::size_t i = 0; i < 3; ++i) n.b2.push_back(weight(state));
      m.nets[f].push_back(n);
    }
  }
  return m;
}

void u32(std::vector<std::uint8_t>& o, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) o.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void u64(std::vector<std::uint8_t>& o, std::uint64_t v) {
  u32(o, static_cast<std::uint32_t>(v));
  u32(o, static_cast<std::uint32_t>(v >> 32));
}
void f32s(std::vector<std::uint8_t>& o, const std::vector<float>& v) {
  for (float x : v) {
    std::uint32_t bits;
    std::memcpy(&bits, &x, 4);
    u32(o, bits);
  }
}

std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes, std::size_t from) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = from; i < bytes.size(); ++i) {
    h ^= bytes[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

// Recomputes the header checksum after a deliberate payload edit.
void fix_checksum(std::vector<std::uint8_t>& blob) {
  const std::uint64_t h = fnv1a(blob, 32);
  for (int b = 0; b < 8; ++b)
    blob[24 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(h >> (8 * b));
}

std::vector<std::uint8_t> encode(const TinyModel& m, std::uint32_t version = 1) {
  std::vector<std::uint8_t> p;
  u32(p, static_cast<std::uint32_t>(m.bank_count));
  u64(p, m.signature);
  u32(p, static_cast<std::uint32_t>(m.max_shift));
  u32(p, m.standardization);
  u32(p, static_cast<std::uint32_t>(m.description.size()));
  p.insert(p.end(), m.description.begin(), m.description.end());
  u32(p, static_cast<std::uint32_t>(m.inputs.size()));
  for (std::int32_t i : m.inputs) u32(p, static_cast<std::uint32_t>(i));
  f32s(p, m.mean);
  f32s(p, m.std);
  for (int f = 0; f < 4; ++f) {
    u32(p, static_cast<std::uint32_t>(m.factor_inputs[f].size()));
    for (std::int32_t i : m.factor_inputs[f]) u32(p, static_cast<std::uint32_t>(i));
    u32(p, static_cast<std::uint32_t>(m.hidden[f]));
    for (const TinyNet& n : m.nets[f]) {
      f32s(p, n.w1);
      f32s(p, n.b1);
      f32s(p, n.w2);
      f32s(p, n.b2);
    }
  }
  std::vector<std::uint8_t> blob = {'L', 'S', 'E', 'F', 'F', 'O', 'R', 'T'};
  u32(blob, version);
  u32(blob, 32);
  u64(blob, p.size());
  u64(blob, 0);
  blob.insert(blob.end(), p.begin(), p.end());
  fix_checksum(blob);
  return blob;
}

Span<const std::uint8_t> span_of(const std::vector<std::uint8_t>& v) {
  return Span<const std::uint8_t>(v.data(), v.size());
}

// The 12 outputs of the naive reference (double precision).
std::vector<double> reference(const TinyModel& m, int shift, const std::vector<float>& x) {
  std::vector<double> out;
  auto sig = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  for (int f = 0; f < 4; ++f) {
    const TinyNet& n = m.nets[f][static_cast<std::size_t>(shift)];
    const std::size_t k = m.factor_inputs[f].size(), h = static_cast<std::size_t>(m.hidden[f]);
    std::vector<double> hid(h);
    for (std::size_t j = 0; j < h; ++j) {
      double a = n.b1[j];
      for (std::size_t i = 0; i < k; ++i)
        a += n.w1[j * k + i] * x[static_cast<std::size_t>(m.factor_inputs[f][i])];
      hid[j] = sig(a);
    }
    for (std::size_t e = 0; e < 3; ++e) {
      double a = n.b2[e];
      for (std::size_t j = 0; j < h; ++j) a += n.w2[e * h + j] * hid[j];
      out.push_back(sig(a));
    }
  }
  return out;
}

Status load(const std::vector<std::uint8_t>& blob, EffortModel& m, std::string* msg = nullptr) {
  return EffortModel::load(span_of(blob), m, msg);
}

}  // namespace

TEST_CASE("an Effort model blob in the documented format loads with every field") {
  const TinyModel t = tiny_model();
  EffortModel m;
  std::string msg;
  REQUIRE(load(encode(t), m, &msg) == Status::kOk);
  CHECK(msg.empty());
  CHECK_FALSE(m.empty());
  CHECK(m.bank_feature_count() == 10);
  CHECK(m.bank_signature() == 0x1234);
  CHECK(m.max_shift() == 1);
  CHECK(m.shift_count() == 9);
  CHECK(m.unshifted_index() == 4);
  CHECK(effort_shift_index(-1, -1, 1) == 0);
  CHECK(effort_shift_index(1, 1, 1) == 8);
  CHECK(m.standardization() == EffortStandardization::kPerGroup);
  CHECK(m.description() == "tiny test model");
  REQUIRE(m.input_count() == 6);
  CHECK(m.input_features()[2] == 4);
  CHECK(m.training_std()[4] == 4.f);
  CHECK(m.hidden_count(EffortFactor::kWeight) == 4);
  CHECK(m.factor_inputs(EffortFactor::kFlow).size() == 6);
  const EffortNetView v = m.net(EffortFactor::kTime, 7);
  CHECK(v.inputs == 4);
  CHECK(v.hidden == 3);
  CHECK(v.w1[5] == t.nets[1][7].w1[5]);
  CHECK(v.b2[2] == t.nets[1][7].b2[2]);
  CHECK(m.net(EffortFactor::kTime, 9).w1.empty());
}

TEST_CASE("evaluate matches a naive forward pass for every shift, and the batch matches evaluate") {
  const TinyModel t = tiny_model();
  EffortModel m;
  REQUIRE(load(encode(t), m) == Status::kOk);
  const int vectors = 5;
  std::vector<float> rows;
  std::uint32_t state = 99;
  for (int i = 0; i < vectors * m.input_count(); ++i) rows.push_back(weight(state) * 2.f);
  std::vector<float> scratch(m.scratch_size(1));
  float out[12];
  for (int v = 0; v < vectors; ++v) {
    const std::vector<float> x(rows.begin() + v * 6, rows.begin() + (v + 1) * 6);
    for (int s = 0; s < m.shift_count(); ++s) {
      REQUIRE(m.evaluate(s, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
              Status::kOk);
      const std::vector<double> ref = reference(t, s, x);
      for (int k = 0; k < 12; ++k)
        CHECK(out[k] == doctest::Approx(ref[static_cast<std::size_t>(k)]).epsilon(1e-5));
    }
  }
  std::vector<float> batch(static_cast<std::size_t>(vectors * m.shift_count() * 12));
  std::vector<float> big_scratch(m.scratch_size(vectors));
  REQUIRE(m.evaluate_all_shifts(Span<const float>(rows), vectors, Span<float>(batch),
                                Span<float>(big_scratch)) == Status::kOk);
  for (int v = 0; v < vectors; ++v) {
    const std::vector<float> x(rows.begin() + v * 6, rows.begin() + (v + 1) * 6);
    for (int s = 0; s < m.shift_count(); ++s) {
      REQUIRE(m.evaluate(s, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
              Status::kOk);
      for (int k = 0; k < 12; ++k) {
        CHECK(batch[static_cast<std::size_t>((v * m.shift_count() + s) * 12 + k)] ==
              doctest::Approx(out[k]).epsilon(1e-5));
      }
    }
  }
  // Bad arguments are refused, not read out of bounds.
  std::vector<float> tiny(1);
  const std::vector<float> x(rows.begin(), rows.begin() + 6);
  CHECK(m.evaluate(9, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
        Status::kInvalidArgument);
  CHECK(m.evaluate(-1, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
        Status::kInvalidArgument);
  CHECK(m.evaluate(0, Span<const float>(rows.data(), 5), Span<float>(out), Span<float>(scratch)) ==
        Status::kInvalidArgument);
  CHECK(m.evaluate(0, Span<const float>(x), Span<float>(out), Span<float>(tiny)) ==
        Status::kBufferTooSmall);
  CHECK(m.evaluate_all_shifts(Span<const float>(rows), vectors, Span<float>(batch),
                              Span<float>(scratch)) == Status::kBufferTooSmall);
  CHECK(m.evaluate_all_shifts(Span<const float>(rows), vectors - 1, Span<float>(batch),
                              Span<float>(big_scratch)) == Status::kInvalidArgument);
  EffortModel empty;
  CHECK(empty.evaluate(0, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
        Status::kInvalidArgument);
}

TEST_CASE("a corrupt Effort model blob is refused with kCorruptData and the byte offset") {
  const std::vector<std::uint8_t> good = encode(tiny_model());
  EffortModel m;
  std::string msg;

  std::vector<std::uint8_t> flipped = good;
  flipped[100] ^= 0x10;
  CHECK(load(flipped, m, &msg) == Status::kCorruptData);
  CHECK(msg.find("checksum") != std::string::npos);
  CHECK(msg.find("byte 24") != std::string::npos);
  CHECK(m.empty());

  std::vector<std::uint8_t> truncated(good.begin(), good.end() - 7);
  CHECK(load(truncated, m, &msg) == Status::kCorruptData);
  CHECK(msg.find("payload size") != std::string::npos);

  CHECK(load(std::vector<std::uint8_t>(good.begin(), good.begin() + 20), m, &msg) ==
        Status::kCorruptData);
  CHECK(msg.find("header") != std::string::npos);

  std::vector<std::uint8_t> magic = good;
  magic[0] = 'X';
  CHECK(load(magic, m, &msg) == Status::kCorruptData);
  CHECK(msg.find("magic") != std::string::npos);

  // Structurally wrong payloads with a valid checksum.
  TinyModel bad_index = tiny_model();
  bad_index.factor_inputs[2][1] = 6;  // beyond the 6 inputs
  CHECK(load(encode(bad_index), m, &msg) == Status::kCorruptData);
  CHECK(msg.find("factor input index 6 is outside") != std::string::npos);

  TinyModel nan_weight = tiny_model();
  nan_weight.nets[3][2].w2[1] = std::nanf("");
  CHECK(load(encode(nan_weight), m, &msg) == Status::kCorruptData);
  CHECK(msg.find("non-finite value in W2") != std::string::npos);

  TinyModel unsorted = tiny_model();
  unsorted.inputs[3] = 2;
  CHECK(load(encode(unsorted), m, &msg) == Status::kCorruptData);
  CHECK(msg.find("ascending") != std::string::npos);

  TinyModel huge_shift = tiny_model();
  huge_shift.max_shift = 1000;
  CHECK(load(encode(huge_shift), m, &msg) == Status::kCorruptData);
  CHECK(msg.find("max shift 1000 is outside") != std::string::npos);

  std::vector<std::uint8_t> trailing = good;
  trailing.push_back(0);
  const std::uint64_t size = trailing.size() - 32;
  for (int b = 0; b < 8; ++b)
    trailing[16 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(size >> (8 * b));
  fix_checksum(trailing);
  CHECK(load(trailing, m, &msg) == Status::kCorruptData);
  CHECK(msg.find("unexpected bytes") != std::string::npos);

  // Every truncation point of the payload (with a consistent header) is refused cleanly.
  for (std::size_t cut = 33; cut < good.size(); cut += 37) {
    std::vector<std::uint8_t> t(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
    const std::uint64_t n = t.size() - 32;
    for (int b = 0; b < 8; ++b)
      t[16 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(n >> (8 * b));
    fix_checksum(t);
    CHECK(load(t, m) == Status::kCorruptData);
  }
}

TEST_CASE("an Effort model of another format version is refused with kVersionMismatch") {
  EffortModel m;
  std::string msg;
  CHECK(load(encode(tiny_model(), 2), m, &msg) == Status::kVersionMismatch);
  CHECK(msg.find("format version 2") != std::string::npos);
  CHECK(msg.find("version 1") != std::string::npos);
  CHECK(m.empty());
  // A model built for another feature bank is refused by check_feature_bank.
  REQUIRE(load(encode(tiny_model()), m) == Status::kOk);
  CHECK(m.check_feature_bank(&msg) == Status::kVersionMismatch);
  CHECK(msg.find("feature bank") != std::string::npos);
}

TEST_CASE("the frozen version-1 model file still loads and evaluates the same") {
  // tests/runtime/data/effort_model_v1.lsm was written by this encoder when format version 1
  // was introduced; regenerate only with LABANSEG_REGENERATE_FIXTURES=1 and a new version.
  const std::string path = test::source_path("tests/runtime/data/effort_model_v1.lsm");
  const std::vector<std::uint8_t> expected = encode(tiny_model());
  if (const char* regen = std::getenv("LABANSEG_REGENERATE_FIXTURES");
      regen && std::string(regen) == "1") {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(expected.data()),
               static_cast<std::streamsize>(expected.size()));
  }
  std::ifstream in(path, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), "missing fixture " << path);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  CHECK(bytes == expected);
  EffortModel m;
  REQUIRE(load(bytes, m) == Status::kOk);
  std::vector<float> scratch(m.scratch_size(1));
  const std::vector<float> x = {0.5f, -0.25f, 1.f, 0.f, -1.5f, 2.f};
  float out[12];
  REQUIRE(m.evaluate(m.unshifted_index(), Span<const float>(x), Span<float>(out),
                     Span<float>(scratch)) == Status::kOk);
  const std::vector<double> ref = reference(tiny_model(), m.unshifted_index(), x);
  for (int k = 0; k < 12; ++k)
    CHECK(out[k] == doctest::Approx(ref[static_cast<std::size_t>(k)]).epsilon(1e-5));
}

TEST_CASE("the standardiser learns z-scores over a set of vectors and applies them") {
  // Three vectors of three features; feature 2 never varies.
  std::vector<float> rows = {1.f, 10.f, 5.f, 2.f, 20.f, 5.f, 3.f, 60.f, 5.f};
  EffortStandardizer s;
  REQUIRE(s.compute(Span<const float>(rows), 3, 3) == Status::kOk);
  CHECK(s.dimension() == 3);
  CHECK(s.mean[0] == doctest::Approx(2.f));
  CHECK(s.mean[1] == doctest::Approx(30.f));
  CHECK(s.scale[0] == doctest::Approx(1.f / std::sqrt(2.f / 3.f)));
  CHECK(s.scale[2] == 0.f);
  REQUIRE(s.apply(Span<float>(rows), 3) == Status::kOk);
  double sum = 0, sq = 0;
  for (int v = 0; v < 3; ++v) {
    sum += rows[static_cast<std::size_t>(v * 3 + 1)];
    sq += rows[static_cast<std::size_t>(v * 3 + 1)] * rows[static_cast<std::size_t>(v * 3 + 1)];
    CHECK(rows[static_cast<std::size_t>(v * 3 + 2)] == 0.f);
  }
  CHECK(sum == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(sq / 3 == doctest::Approx(1.0));
  CHECK(s.compute(Span<const float>(rows), 2, 3) == Status::kInvalidArgument);
  CHECK(s.compute(Span<const float>(rows), 0, 3) == Status::kInvalidArgument);
  CHECK(s.apply(Span<float>(rows.data(), 4), 1) == Status::kInvalidArgument);
  // Fixed statistics (the model's training set).
  const float mean[] = {1.f, 2.f};
  const float sd[] = {2.f, 0.f};
  REQUIRE(s.set(Span<const float>(mean), Span<const float>(sd)) == Status::kOk);
  float v[] = {5.f, 7.f};
  REQUIRE(s.apply(Span<float>(v), 1) == Status::kOk);
  CHECK(v[0] == 2.f);
  CHECK(v[1] == 0.f);
}

TEST_CASE("Effort names and the FNV-1a checksum") {
  CHECK(std::string(effort_factor_name(EffortFactor::kWeight)) == "weight");
  CHECK(std::string(effort_element_name(EffortFactor::kTime, 2)) == "sudden");
  CHECK(std::string(effort_element_name(EffortFactor::kSpace, 0)) == "indirect");
  CHECK(std::string(effort_element_name(EffortFactor::kFlow, 7)) == "unknown");
  const std::uint8_t a[] = {'a'};
  CHECK(effort_model_checksum(Span<const std::uint8_t>(a)) ==
        0xaf63dc4c8601ec8cull);  // FNV-1a 64 of "a"
  CHECK(effort_model_checksum(Span<const std::uint8_t>()) == 0xcbf29ce484222325ull);
  CHECK(effort_bank_signature() != 0);
}
