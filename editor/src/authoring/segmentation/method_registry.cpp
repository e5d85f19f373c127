// The registry of segmentation methods (segmentation.h). The LMA methods are added here too.
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "baseline_methods.h"
#include "lma_methods.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

namespace {

struct Entry {
  const char* name;
  std::unique_ptr<SegmentationMethod> (*make)();
};

const Entry kMethods[] = {
    {"lma", make_lma_method},
    {"lma-paper", make_lma_paper_method},
    {"velocity", make_velocity_method},
    {"kcs", make_kcs_method},
    {"pca", make_pca_method},
    {"grid", make_grid_method},
    {"random", make_random_method},
};

}  // namespace

std::unique_ptr<SegmentationMethod> make_method(const std::string& name) {
  for (const Entry& e : kMethods) {
    if (name == e.name) return e.make();
  }
  return nullptr;
}

const SegmentationMethod* shared_method(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<SegmentationMethod>> instances;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = instances.find(name);
  if (it == instances.end()) {
    std::unique_ptr<SegmentationMethod> m = make_method(name);
    if (m == nullptr) return nullptr;
    it = instances.emplace(name, std::move(m)).first;
  }
  return it->second.get();
}

bool method_needs_effort_model(const std::string& method) { return method == "lma" || method == "lma-paper"; }

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const Entry& e : kMethods) names.emplace_back(e.name);
  return names;
}

MethodParams resolve_params(const SegmentationMethod& method, const MethodParams& overrides) {
  const std::vector<ParamSpec> specs = method.params();
  MethodParams out;
  for (const ParamSpec& p : specs) out[p.name] = p.default_value;
  for (const auto& [name, value] : overrides) {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& p : specs) {
      if (p.name == name) spec = &p;
    }
    if (spec == nullptr) {
      std::ostringstream known;
      for (const ParamSpec& p : specs) known << (p.name == specs.front().name ? "" : ", ") << p.name;
      throw InputError("method " + method.name() + " has no parameter '" + name + "' (it has " +
                       known.str() + ")");
    }
    if (!std::isfinite(value) || value < spec->min_value || value > spec->max_value) {
      std::ostringstream msg;
      msg << "method " << method.name() << ": parameter " << name << " = " << value << " is outside ["
          << spec->min_value << ", " << spec->max_value << "]";
      throw InputError(msg.str());
    }
    out[name] = value;
  }
  return out;
}

}  // namespace labanseg
