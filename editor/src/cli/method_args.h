// The method and its parameters from a command line: --method, --params FILE, --search, --arm.
// Shared by `labanseg segment` and `labanseg batch`, so both read them the same way.
#pragma once

#include <string>

#include "cli_args.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg::cli {

struct MethodChoice {
  std::string name;       // "lma" unless --method or the --params file says otherwise
  MethodParams params;    // every parameter of the method, resolved (defaults + overrides)
  std::string search;     // "pruned" or "dense" (the lma methods' candidate search)
};

// Throws UsageError for an unknown method or option value, InputError for a params file that
// cannot be read or holds another method's parameters.
MethodChoice method_choice(const Args& args);

}  // namespace labanseg::cli
