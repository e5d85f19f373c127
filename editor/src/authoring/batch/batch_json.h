// A summary row as JSON, shared by the summary files and the per-take records (private to the
// batch concern).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/batch/batch_summary.h"

namespace labanseg::batch_json {

nlohmann::json row_to_json(const BatchRow& row);
// Throws InputError "WHERE: ..." naming the missing or mistyped field.
BatchRow row_from_json(const nlohmann::json& j, const std::string& where);
// The JSON text of `path` parsed; InputError "PATH: ..." when it cannot be read or parsed.
nlohmann::json read_json_file(const std::string& path);

}  // namespace labanseg::batch_json
