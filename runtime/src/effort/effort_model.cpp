// Loading and describing an EffortModel (format in effort_model.h).
#include "labanseg/runtime/effort_model.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "labanseg/runtime/feature_bank.h"

namespace labanseg {

const char* effort_factor_name(EffortFactor factor) {
  switch (factor) {
    case EffortFactor::kSpace:
      return "space";
    case EffortFactor::kTime:
      return "time";
    case EffortFactor::kWeight:
      return "weight";
    case EffortFactor::kFlow:
      return "flow";
    default:
      return "unknown";
  }
}

const char* effort_element_name(EffortFactor factor, int element) {
  static const char* const kNames[kEffortFactorCount][kEffortElementCount] = {
      {"indirect", "neutral", "direct"},
      {"sustained", "neutral", "sudden"},
      {"light", "neutral", "strong"},
      {"free", "neutral", "bound"},
  };
  const int f = static_cast<int>(factor);
  if (f < 0 || f >= kEffortFactorCount || element < 0 || element >= kEffortElementCount) {
    return "unknown";
  }
  return kNames[f][element];
}

namespace {
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

std::uint64_t fnv1a_update(std::uint64_t hash, const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= kFnvPrime;
  }
  return hash;
}
}  // namespace

std::uint64_t effort_model_checksum(Span<const std::uint8_t> bytes) {
  return fnv1a_update(kFnvOffset, bytes.data(), bytes.size());
}

std::uint64_t effort_bank_signature() {
  // Fixed for a build of the library: computed once (it builds 4,456 names; every ensemble
  // call checks it).
  static const std::uint64_t signature = [] {
    std::uint64_t hash = kFnvOffset;
    const int n = FeatureBank::feature_count();
    for (int i = 0; i < n; ++i) {
      const std::string name = FeatureBank::feature_name(i) + "\n";
      hash = fnv1a_update(hash, reinterpret_cast<const std::uint8_t*>(name.data()), name.size());
    }
    return hash;
  }();
  return signature;
}

namespace {

// Bounds-checked little-endian reader over the blob; remembers the first failure.
class Reader {
 public:
  Reader(Span<const std::uint8_t> bytes, std::size_t offset) : bytes_(bytes), offset_(offset) {}

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return bytes_.size() - offset_; }

  void fail(const std::string& what) {
    if (!error_.empty()) return;
    char where[48];
    std::snprintf(where, sizeof(where), "byte %zu: ", offset_);
    error_ = where + what;
  }

  std::uint32_t u32(const char* what) {
    std::uint8_t b[4] = {};
    if (!take(b, 4, what)) return 0;
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
           std::uint32_t(b[3]) << 24;
  }
  std::uint64_t u64(const char* what) {
    const std::uint64_t lo = u32(what);
    const std::uint64_t hi = u32(what);
    return lo | hi << 32;
  }
  // An unsigned count in [lo, hi]; fails naming `what` otherwise.
  int count(const char* what, std::uint32_t lo, std::uint32_t hi) {
    const std::size_t at = offset_;
    const std::uint32_t v = u32(what);
    if (!ok()) return 0;
    if (v < lo || v > hi) {
      offset_ = at;
      char msg[160];
      std::snprintf(msg, sizeof(msg), "%s %" PRIu32 " is outside [%" PRIu32 ", %" PRIu32 "]", what,
                    v, lo, hi);
      fail(msg);
      return 0;
    }
    return static_cast<int>(v);
  }
  void floats(std::vector<float>& out, std::size_t n, const char* what) {
    out.resize(n);
    if (n > remaining() / 4) {
      fail(std::string("truncated in ") + what);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t bits = u32(what);
      float v;
      std::memcpy(&v, &bits, 4);
      if (!std::isfinite(v)) {
        offset_ -= 4;
        fail(std::string("non-finite value in ") + what);
        return;
      }
      out[i] = v;
    }
  }
  void ints(std::vector<std::int32_t>& out, std::size_t n, std::int32_t bound, const char* what) {
    out.resize(n);
    if (n > remaining() / 4) {
      fail(std::string("truncated in ") + what);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = static_cast<std::int32_t>(u32(what));
      if (v < 0 || v >= bound) {
        offset_ -= 4;
        char msg[160];
        std::snprintf(msg, sizeof(msg), "%s %" PRId32 " is outside [0, %" PRId32 ")", what, v,
                      bound);
        fail(msg);
        return;
      }
      out[i] = v;
    }
  }
  void text(std::string& out, std::size_t n, const char* what) {
    if (n > remaining()) {
      fail(std::string("truncated in ") + what);
      return;
    }
    out.assign(reinterpret_cast<const char*>(bytes_.data() + offset_), n);
    offset_ += n;
  }

 private:
  bool take(std::uint8_t* b, std::size_t n, const char* what) {
    if (!ok()) return false;
    if (n > remaining()) {
      fail(std::string("truncated: expected ") + what);
      return false;
    }
    std::memcpy(b, bytes_.data() + offset_, n);
    offset_ += n;
    return true;
  }

  Span<const std::uint8_t> bytes_;
  std::size_t offset_ = 0;
  std::string error_;
};

Status fail_with(Status status, const std::string& what, std::string* message) {
  if (message != nullptr) *message = "effort model: " + what;
  return status;
}

}  // namespace

Status EffortModel::load(Span<const std::uint8_t> bytes, EffortModel& out, std::string* message) {
  out = EffortModel();
  if (bytes.size() < kEffortModelHeaderSize) {
    char msg[96];
    std::snprintf(msg, sizeof(msg), "byte 0: %zu bytes is shorter than the %zu-byte header",
                  bytes.size(), kEffortModelHeaderSize);
    return fail_with(Status::kCorruptData, msg, message);
  }
  if (std::memcmp(bytes.data(), kEffortModelMagic, sizeof(kEffortModelMagic)) != 0) {
    return fail_with(Status::kCorruptData,
                     "byte 0: not an Effort model (magic \"LSEFFORT\" expected)", message);
  }
  Reader header(bytes, sizeof(kEffortModelMagic));
  const std::uint32_t version = header.u32("format version");
  if (version != kEffortModelFormatVersion) {
    char msg[160];
    std::snprintf(msg, sizeof(msg),
                  "byte 8: format version %" PRIu32 ", this build reads version %" PRIu32
                  " (retrain with `labanseg train`)",
                  version, kEffortModelFormatVersion);
    return fail_with(Status::kVersionMismatch, msg, message);
  }
  const std::uint32_t header_size = header.u32("header size");
  const std::uint64_t payload_size = header.u64("payload size");
  const std::uint64_t stored_checksum = header.u64("checksum");
  if (header_size != kEffortModelHeaderSize) {
    return fail_with(Status::kCorruptData, "byte 12: header size is not 32", message);
  }
  if (payload_size != bytes.size() - kEffortModelHeaderSize) {
    char msg[160];
    std::snprintf(msg, sizeof(msg),
                  "byte 16: payload size %" PRIu64 " but the blob holds %zu bytes after the header",
                  payload_size, bytes.size() - kEffortModelHeaderSize);
    return fail_with(Status::kCorruptData, msg, message);
  }
  const Span<const std::uint8_t> payload = bytes.subspan(kEffortModelHeaderSize, payload_size);
  const std::uint64_t checksum = effort_model_checksum(payload);
  if (checksum != stored_checksum) {
    char msg[160];
    std::snprintf(msg, sizeof(msg),
                  "byte 24: payload checksum 0x%016" PRIx64 " != stored 0x%016" PRIx64
                  " (file damaged)",
                  checksum, stored_checksum);
    return fail_with(Status::kCorruptData, msg, message);
  }

  EffortModel m;
  Reader r(bytes, kEffortModelHeaderSize);
  m.bank_feature_count_ = r.count("bank feature count", 1, 1u << 24);
  m.bank_signature_ = r.u64("bank signature");
  m.max_shift_ = r.count("max shift", 0, kEffortModelMaxShift);
  const int standardization = r.count("standardisation mode", 0, 1);
  m.standardization_ = static_cast<EffortStandardization>(standardization);
  const int description_size =
      r.count("description length", 0, static_cast<std::uint32_t>(kEffortModelMaxDescription));
  r.text(m.description_, static_cast<std::size_t>(description_size), "description");
  m.input_count_ = r.count("input count", 1, kEffortModelMaxInputs);
  if (r.ok()) {
    const std::size_t u = static_cast<std::size_t>(m.input_count_);
    r.ints(m.input_features_, u, m.bank_feature_count_, "input feature index");
    r.floats(m.training_mean_, u, "training mean");
    r.floats(m.training_std_, u, "training std");
  }
  const std::size_t shifts = static_cast<std::size_t>(effort_shift_count(m.max_shift_));
  for (int f = 0; f < kEffortFactorCount && r.ok(); ++f) {
    FactorNets& nets = m.factors_[f];
    const int k = r.count("factor input count", 1, static_cast<std::uint32_t>(m.input_count_));
    r.ints(nets.inputs, static_cast<std::size_t>(k), m.input_count_, "factor input index");
    nets.hidden = r.count("hidden count", 1, kEffortModelMaxHidden);
    if (!r.ok()) break;
    const std::size_t h = static_cast<std::size_t>(nets.hidden);
    const std::size_t per_shift = h * static_cast<std::size_t>(k) + h + 3 * h + 3;
    if (per_shift * shifts > r.remaining() / 4) {
      r.fail("truncated: the nets of factor " + std::string(effort_factor_name(EffortFactor(f))) +
             " need more bytes than remain");
      break;
    }
    nets.w1.resize(shifts * h * static_cast<std::size_t>(k));
    nets.b1.resize(shifts * h);
    nets.w2.resize(shifts * 3 * h);
    nets.b2.resize(shifts * 3);
    std::vector<float> tmp;
    for (std::size_t s = 0; s < shifts && r.ok(); ++s) {
      r.floats(tmp, h * static_cast<std::size_t>(k), "W1");
      std::memcpy(nets.w1.data() + s * h * static_cast<std::size_t>(k), tmp.data(), tmp.size() * 4);
      r.floats(tmp, h, "b1");
      std::memcpy(nets.b1.data() + s * h, tmp.data(), tmp.size() * 4);
      r.floats(tmp, 3 * h, "W2");
      std::memcpy(nets.w2.data() + s * 3 * h, tmp.data(), tmp.size() * 4);
      r.floats(tmp, 3, "b2");
      std::memcpy(nets.b2.data() + s * 3, tmp.data(), tmp.size() * 4);
    }
  }
  if (r.ok() && r.remaining() != 0) r.fail("unexpected bytes after the last factor's nets");
  if (r.ok()) {
    for (int i = 1; i < m.input_count_; ++i) {
      if (m.input_features_[i] <= m.input_features_[i - 1]) {
        r.fail("input feature indices are not strictly ascending");
        break;
      }
    }
    for (int i = 0; i < m.input_count_ && r.ok(); ++i) {
      if (!(m.training_std_[i] >= 0.f)) r.fail("negative training std");
    }
  }
  if (!r.ok()) return fail_with(Status::kCorruptData, r.error(), message);
  out = std::move(m);
  return Status::kOk;
}

Status EffortModel::check_feature_bank(std::string* message) const {
  const int count = FeatureBank::feature_count();
  if (count != bank_feature_count_) {
    char msg[200];
    std::snprintf(msg, sizeof(msg),
                  "built for a feature bank of %d features, this build has %d (retrain with "
                  "`labanseg train`)",
                  bank_feature_count_, count);
    return fail_with(Status::kVersionMismatch, msg, message);
  }
  const std::uint64_t signature = effort_bank_signature();
  if (signature != bank_signature_) {
    char msg[200];
    std::snprintf(msg, sizeof(msg),
                  "built for another feature bank (signature 0x%016" PRIx64
                  ", this build 0x%016" PRIx64 "; retrain with `labanseg train`)",
                  bank_signature_, signature);
    return fail_with(Status::kVersionMismatch, msg, message);
  }
  return Status::kOk;
}

Span<const std::int32_t> EffortModel::factor_inputs(EffortFactor f) const {
  const int i = static_cast<int>(f);
  if (i < 0 || i >= kEffortFactorCount) return {};
  return factors_[i].inputs;
}

int EffortModel::hidden_count(EffortFactor f) const {
  const int i = static_cast<int>(f);
  return i < 0 || i >= kEffortFactorCount ? 0 : factors_[i].hidden;
}

EffortNetView EffortModel::net(EffortFactor f, int shift) const {
  const int i = static_cast<int>(f);
  if (i < 0 || i >= kEffortFactorCount || shift < 0 || shift >= shift_count() || empty()) return {};
  const FactorNets& n = factors_[i];
  const std::size_t h = static_cast<std::size_t>(n.hidden);
  const std::size_t k = n.inputs.size();
  const std::size_t s = static_cast<std::size_t>(shift);
  EffortNetView v;
  v.inputs = static_cast<int>(k);
  v.hidden = n.hidden;
  v.w1 = Span<const float>(n.w1.data() + s * h * k, h * k);
  v.b1 = Span<const float>(n.b1.data() + s * h, h);
  v.w2 = Span<const float>(n.w2.data() + s * 3 * h, 3 * h);
  v.b2 = Span<const float>(n.b2.data() + s * 3, 3);
  return v;
}

}  // namespace labanseg
