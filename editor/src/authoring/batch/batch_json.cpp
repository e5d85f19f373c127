#include "batch_json.h"

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg::batch_json {

namespace {

template <typename T>
T field(const nlohmann::json& j, const char* name, const std::string& where) {
  if (!j.contains(name)) throw InputError(where + ": \"" + name + "\" is missing");
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": \"" + name + "\" has the wrong type (" + j.at(name).dump() + ")");
  }
}

}  // namespace

nlohmann::json row_to_json(const BatchRow& row) {
  nlohmann::json j;
  j["take"] = row.take;
  j["format"] = row.format;
  j["duration_s"] = row.duration_s;
  j["segments"] = row.segments;
  j["elements"] = nlohmann::json::object();
  for (int c = 0; c < kSummaryElementCount; ++c) j["elements"][summary_element_name(c)] = row.elements[static_cast<std::size_t>(c)];
  j["seconds"] = row.seconds;
  j["status"] = row.ok ? "ok" : "failed";
  j["error"] = row.error;
  j["reused"] = row.reused;
  return j;
}

BatchRow row_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": not an object");
  BatchRow row;
  row.take = field<std::string>(j, "take", where);
  row.format = field<std::string>(j, "format", where);
  row.duration_s = field<double>(j, "duration_s", where);
  row.segments = field<int>(j, "segments", where);
  const nlohmann::json elements = field<nlohmann::json>(j, "elements", where);
  for (int c = 0; c < kSummaryElementCount; ++c) {
    row.elements[static_cast<std::size_t>(c)] = field<int>(elements, summary_element_name(c), where + ": elements");
  }
  row.seconds = field<double>(j, "seconds", where);
  const std::string status = field<std::string>(j, "status", where);
  if (status != "ok" && status != "failed") throw InputError(where + ": \"status\" is \"" + status + "\", not ok or failed");
  row.ok = status == "ok";
  row.error = field<std::string>(j, "error", where);
  row.reused = field<bool>(j, "reused", where);
  return row;
}

nlohmann::json read_json_file(const std::string& path) {
  const std::string text = read_file_bytes(path, std::size_t(1) << 30);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw InputError::in_file(path, "is not valid JSON");
  return j;
}

}  // namespace labanseg::batch_json
