// The trained Effort classifier as the runtime sees it (paper 4.1-4.2; DESIGN.md method
// steps 5-8 and 11): an immutable model read from one versioned, checksummed byte blob, and
// the feature standardiser that goes with it.
//
// What the model computes. Its input is one vector of `input_count()` features: the bank
// features the trainer selected (`input_features()`, ascending FeatureBank indices), each
// standardised (see EffortStandardizer). For each factor (Space, Time, Weight, Flow) and each
// boundary shift (i, j) in [-s, s]^2 it holds a two-layer sigmoid net reading that factor's
// inputs (`factor_inputs()`, a subset of the vector):
//   h = sigmoid(W1 x_f + b1)   (H_f units; any PCA of the trainer is already folded into W1)
//   y = sigmoid(W2 h + b2)     (3 outputs: indulging, neutral, condensing)
// The 12 outputs of one classifier are factor-major: out[3 * factor + element].
// A prediction is "confident" when the winning output exceeds the sum of the other two.
//
// Shifts. Classifier (i, j) was trained on clips whose start moved by i frames and end by j
// frames (30 Hz). Index k = (i + s) * (2s + 1) + (j + s); the unshifted classifier is
// k = s * (2s + 1) + s. For a candidate segment [a, b] classifier k reads frames [a+i, b+j].
//
// File format, version 1 (all integers little-endian, floats IEEE-754 binary32 LE):
//   header (32 bytes): magic "LSEFFORT" (8) | u32 format version | u32 header size (32)
//                      | u64 payload size in bytes | u64 FNV-1a 64 checksum of the payload
//   payload:  u32 bank feature count | u64 bank signature (effort_bank_signature)
//             | u32 max shift s | u32 standardisation (EffortStandardization)
//             | u32 description length | description bytes (UTF-8, no terminator)
//             | u32 input count U | i32 bank index[U] | f32 training mean[U] | f32 training std[U]
//             | per factor (Space, Time, Weight, Flow):
//                 u32 K_f | i32 input index[K_f] (into the U inputs) | u32 hidden H_f
//                 | per shift k = 0 .. (2s+1)^2 - 1: f32 W1[H_f][K_f] | f32 b1[H_f]
//                                                   | f32 W2[3][H_f] | f32 b2[3]
//   The payload must end exactly after the last factor.
//
// Ownership and cost: load() copies what it needs (allocates once); evaluation never
// allocates, never throws, and is const (thread-safe) — the caller passes scratch floats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

enum class EffortFactor : std::uint8_t { kSpace, kTime, kWeight, kFlow, kCount };
constexpr int kEffortFactorCount = 4;
constexpr int kEffortElementCount = 3;  // 0 indulging, 1 neutral, 2 condensing
constexpr int kEffortOutputCount = kEffortFactorCount * kEffortElementCount;  // 12

// "space", "time", "weight", "flow".
const char* effort_factor_name(EffortFactor factor);
// The element's name for a factor: element 0 "indirect"/"sustained"/"light"/"free",
// 1 "neutral", 2 "direct"/"sudden"/"strong"/"bound". Never null.
const char* effort_element_name(EffortFactor factor, int element);

// Number of shift classifiers for a maximum shift of `max_shift` frames: (2s+1)^2.
constexpr int effort_shift_count(int max_shift) {
  return (2 * max_shift + 1) * (2 * max_shift + 1);
}
// Index of classifier (start shift i, end shift j), both in [-max_shift, max_shift] frames.
constexpr int effort_shift_index(int start_shift, int end_shift, int max_shift) {
  return (start_shift + max_shift) * (2 * max_shift + 1) + (end_shift + max_shift);
}

// How the trainer standardised features, and therefore what the model expects at test time.
enum class EffortStandardization : std::uint32_t {
  // z-scores with the training set's mean/std (training_mean/std()).
  kTrainingSet = 0,
  // z-scores within each action when training; at test time over the takes (or a take's
  // candidate windows) being classified — features that travel across actions.
  kPerGroup = 1,
};

constexpr char kEffortModelMagic[8] = {'L', 'S', 'E', 'F', 'F', 'O', 'R', 'T'};
constexpr std::uint32_t kEffortModelFormatVersion = 1;
constexpr std::size_t kEffortModelHeaderSize = 32;
// Sanity limits a loaded file must respect (a corrupt size never causes a giant allocation).
constexpr int kEffortModelMaxShift = 15;
constexpr int kEffortModelMaxInputs = 65536;
constexpr int kEffortModelMaxHidden = 1024;
constexpr std::size_t kEffortModelMaxDescription = 65536;

// FNV-1a 64 over `bytes` (the payload checksum of the file format).
std::uint64_t effort_model_checksum(Span<const std::uint8_t> bytes);
// A signature of the linked FeatureBank: FNV-1a 64 over every feature_name(i) in order, each
// followed by '\n'. A model built for another bank is refused by check_feature_bank().
// The first call allocates (builds the names) and keeps the value; later calls only read it.
std::uint64_t effort_bank_signature();

// One net's weights for one shift, views into the model (row-major).
struct EffortNetView {
  int inputs = 0;        // K_f
  int hidden = 0;        // H_f
  Span<const float> w1;  // H_f x K_f
  Span<const float> b1;  // H_f
  Span<const float> w2;  // 3 x H_f
  Span<const float> b2;  // 3
};

class EffortModel {
 public:
  EffortModel() = default;
  EffortModel(EffortModel&&) = default;
  EffortModel& operator=(EffortModel&&) = default;
  EffortModel(const EffortModel&) = delete;
  EffortModel& operator=(const EffortModel&) = delete;

  // Reads a model blob into `out` (replacing what it held). Returns kVersionMismatch for a
  // blob of another format version, kCorruptData for a bad magic, a truncated blob, a checksum
  // that does not match, sizes beyond the limits above, out-of-range indices or non-finite
  // weights. On failure `out` is left empty and `message` (when given) says what and at which
  // byte offset, e.g. "effort model: byte 12: payload checksum 0x... != stored 0x...".
  static Status load(Span<const std::uint8_t> bytes, EffortModel& out,
                     std::string* message = nullptr);

  // kVersionMismatch (with a message) when the model was built for a feature bank with
  // another feature count or signature than the linked one.
  Status check_feature_bank(std::string* message = nullptr) const;

  bool empty() const { return input_count_ == 0; }
  int bank_feature_count() const { return bank_feature_count_; }
  std::uint64_t bank_signature() const { return bank_signature_; }
  int max_shift() const { return max_shift_; }
  int shift_count() const { return effort_shift_count(max_shift_); }
  int unshifted_index() const { return effort_shift_index(0, 0, max_shift_); }
  EffortStandardization standardization() const { return standardization_; }
  const std::string& description() const { return description_; }

  // U: the length of every input vector.
  int input_count() const { return input_count_; }
  // Bank feature index of each input (ascending).
  Span<const std::int32_t> input_features() const { return input_features_; }
  // Mean and standard deviation of each input over the training clips, in bank units
  // (for kTrainingSet standardisation, or as a fallback when too few vectors are at hand).
  Span<const float> training_mean() const { return training_mean_; }
  Span<const float> training_std() const { return training_std_; }

  // Which of the U inputs factor `f` reads (indices into the input vector), and its net sizes.
  Span<const std::int32_t> factor_inputs(EffortFactor f) const;
  int hidden_count(EffortFactor f) const;
  // Weights of factor `f`'s net for shift `shift` (0 <= shift < shift_count()).
  EffortNetView net(EffortFactor f, int shift) const;

  // Floats of scratch that evaluate() (vectors = 1) or evaluate_all_shifts() needs.
  std::size_t scratch_size(int vectors) const;

  // The 12 outputs of classifier `shift` for one standardised input vector `x` (size U).
  // kInvalidArgument for a bad shift or wrong-sized spans; kBufferTooSmall for short scratch.
  Status evaluate(int shift, Span<const float> x, Span<float> out12, Span<float> scratch) const;

  // Every classifier on each of `count` standardised vectors (`rows`: count x U row-major):
  // out[(v * shift_count() + k) * 12 + 3 * f + e]. Batched as matrix products.
  Status evaluate_all_shifts(Span<const float> rows, int count, Span<float> out,
                             Span<float> scratch) const;

 private:
  struct FactorNets {
    std::vector<std::int32_t> inputs;  // K_f indices into the U inputs
    int hidden = 0;
    // All shifts stacked: w1 is (shifts * H) x K row-major, b1 shifts * H,
    // w2 is shifts x 3 x H, b2 shifts x 3.
    std::vector<float> w1, b1, w2, b2;
  };

  int bank_feature_count_ = 0;
  std::uint64_t bank_signature_ = 0;
  int max_shift_ = 0;
  EffortStandardization standardization_ = EffortStandardization::kTrainingSet;
  std::string description_;
  int input_count_ = 0;
  std::vector<std::int32_t> input_features_;
  std::vector<float> training_mean_, training_std_;
  FactorNets factors_[kEffortFactorCount];
};

// Mean and spread per input, learned over a set of feature vectors (the test-time
// standardisation over the takes, or a take's candidate windows, being classified) and
// applied as z = (x - mean) * scale with scale = 1 / std (0 for a feature that does not vary).
struct EffortStandardizer {
  // Below this std (absolute) a feature is constant for the standardiser: scale 0.
  static constexpr float kMinStd = 1e-6f;

  std::vector<float> mean;
  std::vector<float> scale;

  int dimension() const { return static_cast<int>(mean.size()); }

  // Population mean/std over `count` vectors of `dimension` floats (`rows`, row-major).
  // kInvalidArgument when count < 1 or the span is not count x dimension. Allocates only when
  // the dimension changes. A feature whose std is below `min_std` (absolute) gets scale 0.
  Status compute(Span<const float> rows, int count, int dimension, float min_std = kMinStd);
  // Uses given statistics (e.g. EffortModel::training_mean/std()).
  Status set(Span<const float> mean_in, Span<const float> std_in, float min_std = kMinStd);
  // Standardises `count` vectors in place. kInvalidArgument for a wrong-sized span.
  Status apply(Span<float> rows, int count) const;
};

}  // namespace labanseg
