#include "labanseg/authoring/segmentation/params_file.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {

std::string params_to_json(const ParamsFile& file) {
  nlohmann::json j;
  j["method"] = file.method;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : file.params) params[name] = value;
  j["params"] = params;
  j["tuned_on"] = file.tuned_on;
  j["score"] = file.score;
  return j.dump(2) + "\n";
}

void write_params_file(const std::string& path, const ParamsFile& file) {
  write_file_atomically(path, std::string_view(params_to_json(file)));
}

ParamsFile parse_params_file(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError::at_byte(path, e.byte > 0 ? e.byte - 1 : 0,
                              "not valid JSON: expected a params file "
                              "{\"method\": ..., \"params\": {...}}");
  }
  if (!j.is_object())
    throw InputError::in_file(path, "expected a JSON object {\"method\": ..., \"params\": {...}}");
  ParamsFile out;
  if (!j.contains("method") || !j["method"].is_string()) {
    throw InputError::in_file(path, "expected \"method\" to be a method name string");
  }
  out.method = j["method"].get<std::string>();
  if (!j.contains("params") || !j["params"].is_object()) {
    throw InputError::in_file(path, "expected \"params\" to be an object of name: number");
  }
  for (const auto& [name, value] : j["params"].items()) {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      throw InputError::in_file(path, "parameter \"" + name + "\" must be a finite number");
    }
    out.params[name] = value.get<double>();
  }
  if (j.contains("tuned_on") && j["tuned_on"].is_array()) {
    for (const auto& t : j["tuned_on"]) {
      if (t.is_string()) out.tuned_on.push_back(t.get<std::string>());
    }
  }
  if (j.contains("score") && j["score"].is_number()) out.score = j["score"].get<double>();
  return out;
}

ParamsFile read_params_file(const std::string& path) {
  return parse_params_file(read_file_bytes(path, std::size_t(16) << 20), path);
}

}  // namespace labanseg
