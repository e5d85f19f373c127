#include "effort_model_path.h"

#include <filesystem>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg::cli {

std::string effort_model_path(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  const std::string relative = "assets/models/effort.lsm";
  if (std::filesystem::exists(relative)) return relative;
#ifdef LABANSEG_SOURCE_DIR
  const std::string in_source = std::string(LABANSEG_SOURCE_DIR) + "/" + relative;
  if (std::filesystem::exists(in_source)) return in_source;
#endif
  throw InputError("no Effort model at " + relative + " (train one with `labanseg train --out " + relative +
                   "` or pass --model FILE)");
}

}  // namespace labanseg::cli
