#include "labanseg/authoring/batch/batch_record.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "batch_json.h"
#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace fs = std::filesystem;

namespace labanseg {

namespace {

constexpr const char* kFormat = "labanseg-batch-record";
constexpr int kVersion = 1;

nlohmann::json stamp_json(const BatchStamp& s) {
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [name, value] : s.parameters) parameters[name] = value;
  return {{"program", s.program},       {"method", s.method}, {"parameters", parameters},
          {"model", s.model},           {"roles", s.roles},   {"take_bytes", s.take_bytes},
          {"take_mtime_ns", s.take_mtime_ns}, {"heatmap", s.heatmap}};
}

}  // namespace

bool BatchStamp::operator==(const BatchStamp& o) const {
  return program == o.program && method == o.method && parameters == o.parameters && model == o.model &&
         roles == o.roles && take_bytes == o.take_bytes && take_mtime_ns == o.take_mtime_ns && heatmap == o.heatmap;
}

std::string file_digest(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%016" PRIx64, h);
  return std::string("fnv1a64:") + text;
}

void stamp_take_file(const std::string& path, BatchStamp& stamp) {
  std::error_code ec;
  stamp.take_bytes = fs::file_size(path, ec);
  if (ec) throw InputError::in_file(path, "cannot be read (" + ec.message() + ")");
  const fs::file_time_type time = fs::last_write_time(path, ec);
  if (ec) throw InputError::in_file(path, "cannot be read (" + ec.message() + ")");
  stamp.take_mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
}

std::optional<BatchRow> up_to_date_row(const std::string& record_path, const BatchStamp& stamp,
                                       const std::vector<std::string>& outputs) {
  std::error_code ec;
  if (!fs::exists(record_path, ec)) return std::nullopt;
  for (const std::string& output : outputs) {
    if (!fs::exists(output, ec)) return std::nullopt;
  }
  try {
    const nlohmann::json j = batch_json::read_json_file(record_path);
    if (!j.is_object() || j.value("format", "") != kFormat || j.value("version", 0) != kVersion) return std::nullopt;
    if (!j.contains("stamp") || j["stamp"] != stamp_json(stamp)) return std::nullopt;
    BatchRow row = batch_json::row_from_json(j.at("row"), record_path);
    if (!row.ok) return std::nullopt;
    row.reused = true;
    return row;
  } catch (const InputError&) {
    return std::nullopt;  // an unreadable record: redo the take
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

void write_batch_record(const std::string& record_path, const BatchStamp& stamp, const BatchRow& row) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["stamp"] = stamp_json(stamp);
  BatchRow stored = row;
  stored.reused = false;
  j["row"] = batch_json::row_to_json(stored);
  write_file_atomically(record_path, j.dump(1) + "\n");
}

}  // namespace labanseg
