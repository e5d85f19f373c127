// From a training run to the runtime's immutable EffortModel (the ozz pattern: a mutable raw
// description, a builder, a versioned blob; format in labanseg/runtime/effort_model.h).
//
// Building folds each factor's PCA into its first layer (DESIGN.md method step 11): for
// standardised inputs x_f, z = x_f A + c (the PCA projection) and h = sigmoid(W z + b) become
// h = sigmoid(W1 x_f + b1) with W1 = W A^T and b1 = b + W c, so the runtime never sees PCA.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "labanseg/authoring/effort/effort_training.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

struct RawEffortNet {
  int inputs = 0, hidden = 0;
  std::vector<float> w1, b1, w2, b2;  // H x K, H, 3 x H, 3 (row-major)
};

// Everything a model file holds, as plain data.
struct RawEffortModel {
  int bank_feature_count = 0;
  std::uint64_t bank_signature = 0;
  int max_shift = 0;
  EffortStandardization standardization = EffortStandardization::kTrainingSet;
  std::string description;
  std::vector<std::int32_t> input_features;                     // ascending bank indices (U)
  std::vector<float> training_mean, training_std;               // U each
  std::vector<std::int32_t> factor_inputs[kEffortFactorCount];  // indices into the U inputs
  int hidden[kEffortFactorCount] = {0, 0, 0, 0};
  std::vector<RawEffortNet> nets[kEffortFactorCount];  // one per shift index

  bool operator==(const RawEffortModel& other) const;
};

// Builds the raw model of a training run: inputs are the selection's union of features; PCA
// folded into W1. `bank_feature_count`/`bank_signature` name the feature bank the features
// came from (FeatureBank::feature_count(), effort_bank_signature()).
RawEffortModel build_raw_effort_model(const EffortTrainedModel& trained, int bank_feature_count,
                                      std::uint64_t bank_signature, const std::string& description);

// The file bytes of `raw`. Throws std::invalid_argument when sizes are inconsistent or beyond
// the format's limits.
std::vector<std::uint8_t> serialize_effort_model(const RawEffortModel& raw);

// The raw description of a loaded model (serialising it gives back the same bytes).
RawEffortModel raw_effort_model(const EffortModel& model);

// Writes a model file (atomically: a temporary file renamed into place). Throws InputError.
void write_effort_model_file(const std::string& path, const RawEffortModel& raw);
// Reads and loads a model file. Throws InputError "PATH: effort model: byte N: ..." for an
// unreadable, corrupt or wrong-version file; `status` (when given) receives the Status.
EffortModel read_effort_model_file(const std::string& path, Status* status = nullptr);

}  // namespace labanseg
