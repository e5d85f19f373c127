#include "labanseg/authoring/evaluation/benchmark_suite.h"

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {

namespace {

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string resolve(const std::string& folder, const std::string& path) {
  return path.empty() || path[0] == '/' ? path : folder + path;
}

// The string member `key` of `object` (at `where` for errors), `fallback` when absent.
std::string string_member(const std::string& file, const nlohmann::json& object, const char* key,
                          const std::string& where, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) throw InputError::in_file(file, where + ": expected a string member \"" + key + "\"");
    return "";
  }
  if (!it->is_string()) throw InputError::in_file(file, where + "/" + key + ": expected a string");
  return it->get<std::string>();
}

}  // namespace

const SuiteSource& Suite::source(const std::string& name) const {
  std::string names;
  for (const SuiteSource& s : sources) {
    if (s.name == name) return s;
    names += (names.empty() ? "" : ", ") + s.name;
  }
  throw InputError::in_file(path, "no source named '" + name + "' (sources: " + names + ")");
}

Suite read_suite(const std::string& path) {
  const nlohmann::json doc = nlohmann::json::parse(read_file_bytes(path, 16 << 20), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    throw InputError::in_file(path, "expected a JSON object {\"version\": 1, \"sources\": [...]}");
  }
  if (doc.value("version", 0) != 1) throw InputError::in_file(path, "expected \"version\": 1");
  const auto sources = doc.find("sources");
  if (sources == doc.end() || !sources->is_array() || sources->empty()) {
    throw InputError::in_file(path, "expected a non-empty array \"sources\"");
  }
  Suite suite;
  suite.path = path;
  const std::string folder = folder_of(path);
  for (std::size_t i = 0; i < sources->size(); ++i) {
    const nlohmann::json& s = (*sources)[i];
    const std::string where = "/sources/" + std::to_string(i);
    if (!s.is_object()) throw InputError::in_file(path, where + ": expected an object");
    SuiteSource source;
    source.name = string_member(path, s, "name", where, true);
    source.description = string_member(path, s, "description", where, false);
    if (s.contains("tuned")) {
      if (!s["tuned"].is_boolean()) throw InputError::in_file(path, where + "/tuned: expected true or false");
      source.tuned = s["tuned"].get<bool>();
    }
    for (const SuiteSource& other : suite.sources) {
      if (other.name == source.name) throw InputError::in_file(path, where + ": a second source named '" + source.name + "'");
    }
    const auto takes = s.find("takes");
    if (takes == s.end() || !takes->is_array() || takes->empty()) {
      throw InputError::in_file(path, where + ": expected a non-empty array \"takes\"");
    }
    for (std::size_t k = 0; k < takes->size(); ++k) {
      const std::string at = where + "/takes/" + std::to_string(k);
      const nlohmann::json& t = (*takes)[k];
      if (!t.is_object()) throw InputError::in_file(path, at + ": expected an object");
      SuiteTake take;
      take.take = resolve(folder, string_member(path, t, "take", at, true));
      take.truth = resolve(folder, string_member(path, t, "truth", at, false));
      take.behaviours = resolve(folder, string_member(path, t, "behaviours", at, false));
      if (take.truth.empty() && take.behaviours.empty()) {
        throw InputError::in_file(path, at + ": expected \"truth\" (motion spans) or \"behaviours\" (or both)");
      }
      if (take.truth.empty() && source.tuned) {
        throw InputError::in_file(path, at + ": a take of a tuned source needs \"truth\" (motion spans)");
      }
      take.roles = resolve(folder, string_member(path, t, "roles", at, false));
      source.takes.push_back(take);
    }
    suite.sources.push_back(source);
  }
  return suite;
}

LoadedSource load_source(const SuiteSource& source) {
  LoadedSource out;
  out.name = source.name;
  for (const SuiteTake& t : source.takes) {
    out.takes.push_back(load_eval_take(t.take, t.truth, t.behaviours, t.roles));
    for (const auto& group : spans_by_annotator(out.takes.back().truth)) {
      out.truth_spans += static_cast<int>(group.size());
    }
  }
  return out;
}

double similarity_per_span(const MatchCounts& counts, int truth_spans) {
  return truth_spans > 0 ? counts.similarity() / truth_spans : 0.0;
}

double suite_objective(const SegmentationMethod& method, const MethodParams& params,
                       const std::vector<LoadedSource>& sources, double tolerance_s,
                       const MethodContext& context) {
  if (sources.empty()) return 0.0;
  double sum = 0.0;
  for (const LoadedSource& s : sources) {
    sum += similarity_per_span(score_method(method, params, s.takes, tolerance_s, context), s.truth_spans);
  }
  return sum / static_cast<double>(sources.size());
}

}  // namespace labanseg
