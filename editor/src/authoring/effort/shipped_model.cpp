#include "labanseg/authoring/effort/shipped_model.h"

#include <filesystem>

namespace labanseg {

std::string find_shipped_effort_model(const char* source_dir) {
  const std::string relative = kShippedEffortModel;
  if (std::filesystem::exists(relative)) return relative;
  if (source_dir != nullptr) {
    const std::string in_source = std::string(source_dir) + "/" + relative;
    if (std::filesystem::exists(in_source)) return in_source;
  }
  return "";
}

}  // namespace labanseg
