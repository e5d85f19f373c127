// Where commands find the Effort model when --model is not given.
#pragma once

#include <string>

namespace labanseg::cli {

// `explicit_path` when not empty; else assets/models/effort.lsm under the current folder, else
// the one in the source tree this binary was built from. Throws InputError when none exists.
std::string effort_model_path(const std::string& explicit_path);

}  // namespace labanseg::cli
