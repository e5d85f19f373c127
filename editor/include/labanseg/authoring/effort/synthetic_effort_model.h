// A model with random weights but real shapes, for tests and benchmarks that need an
// EffortModel whose cost (inputs per factor, hidden units, shifts) is realistic before or
// without training. Its outputs carry no meaning.
#pragma once

#include <array>
#include <cstdint>

#include "labanseg/authoring/effort/effort_model_builder.h"

namespace labanseg {

struct SyntheticModelShape {
  // The paper's sizes: 84, 72, 75, 57 inputs (PCA folded into the first layer) and 3, 3, 5, 8
  // hidden units for Space, Time, Weight, Flow [4.1].
  std::array<int, kEffortFactorCount> inputs{{84, 72, 75, 57}};
  std::array<int, kEffortFactorCount> hidden{{3, 3, 5, 8}};
  int max_shift = 5;
  EffortStandardization standardization = EffortStandardization::kPerGroup;
  std::uint64_t seed = 1;
};

// Each factor reads its own evenly spread bank features; weights ~ N(0, 1/sqrt(inputs)).
RawEffortModel synthetic_effort_model(const SyntheticModelShape& shape);
// The same, loaded (throws InputError if it does not load: a bug).
EffortModel load_synthetic_effort_model(const SyntheticModelShape& shape);

}  // namespace labanseg
