// Where a tool finds the shipped Effort model, assets/models/effort.lsm, when it is given none:
// under the working folder, else in the source tree the tool was built from. The CLI and the
// samples share it (each passes its own LABANSEG_SOURCE_DIR).
#pragma once

#include <string>

namespace labanseg {

constexpr const char* kShippedEffortModel = "assets/models/effort.lsm";

// The path of the shipped model, or "" when neither place holds it. `source_dir` may be null.
std::string find_shipped_effort_model(const char* source_dir);

}  // namespace labanseg
