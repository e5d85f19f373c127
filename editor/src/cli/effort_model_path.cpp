#include "effort_model_path.h"

#include "labanseg/authoring/effort/shipped_model.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg::cli {

std::string effort_model_path(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
#ifdef LABANSEG_SOURCE_DIR
  const std::string found = find_shipped_effort_model(LABANSEG_SOURCE_DIR);
#else
  const std::string found = find_shipped_effort_model(nullptr);
#endif
  if (!found.empty()) return found;
  const std::string relative = kShippedEffortModel;
  throw InputError("no Effort model at " + relative + " (train one with `labanseg train --out " + relative +
                   "` or pass --model FILE)");
}

}  // namespace labanseg::cli
