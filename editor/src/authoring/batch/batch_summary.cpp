#include "labanseg/authoring/batch/batch_summary.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "batch_json.h"
#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace fs = std::filesystem;

namespace labanseg {

namespace {

constexpr const char* kFormat = "labanseg-batch-summary";
constexpr int kVersion = 1;

EffortFactor column_factor(int column) { return static_cast<EffortFactor>(column / 2); }
int column_element(int column) { return column % 2 == 0 ? 0 : 2; }

// A CSV field: quoted (inner quotes doubled) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(double v, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string summary_csv(const BatchSummary& summary) {
  std::string out = "take,format,duration_s,segments";
  for (int c = 0; c < kSummaryElementCount; ++c) out += std::string(",") + summary_element_name(c);
  out += ",seconds,status,error,reused\n";
  for (const BatchRow& r : summary.rows) {
    out += csv_field(r.take) + "," + csv_field(r.format) + "," + number_text(r.duration_s, "%.3f") + "," +
           std::to_string(r.segments);
    for (int count : r.elements) out += "," + std::to_string(count);
    out += "," + number_text(r.seconds, "%.3f") + "," + (r.ok ? "ok" : "failed") + "," + csv_field(r.error) + "," +
           (r.reused ? "yes" : "no") + "\n";
  }
  return out;
}

nlohmann::json summary_json(const BatchSummary& summary) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["shard"] = summary.shard ? nlohmann::json{{"index", summary.shard->index}, {"count", summary.shard->count}}
                             : nlohmann::json(nullptr);
  j["method"] = summary.method;
  j["takes"] = nlohmann::json::array();
  for (const BatchRow& r : summary.rows) j["takes"].push_back(batch_json::row_to_json(r));
  const BatchTotals t = batch_totals(summary.rows);
  j["totals"] = {{"takes", t.takes}, {"ok", t.ok}, {"failed", t.failed}, {"reused", t.reused},
                 {"segments", t.segments}};
  return j;
}

}  // namespace

const char* summary_element_name(int column) {
  return effort_element_name(column_factor(column), column_element(column));
}

BatchRow summary_row(const std::string& take, const std::string& format, double duration_s,
                     const SegmentsFile& file, double seconds) {
  BatchRow row;
  row.take = take;
  row.format = format;
  row.duration_s = duration_s;
  row.segments = static_cast<int>(file.segments.size());
  for (const StoredSegment& s : file.segments) {
    if (!s.segment.has_effort) continue;
    for (int c = 0; c < kSummaryElementCount; ++c) {
      if (winning_element(s.segment, column_factor(c)) == column_element(c)) ++row.elements[static_cast<std::size_t>(c)];
    }
  }
  row.seconds = seconds;
  row.ok = true;
  return row;
}

BatchTotals batch_totals(const std::vector<BatchRow>& rows) {
  BatchTotals t;
  for (const BatchRow& r : rows) {
    ++t.takes;
    (r.ok ? t.ok : t.failed) += 1;
    t.reused += r.reused ? 1 : 0;
    t.segments += r.segments;
  }
  return t;
}

std::string summary_stem(const std::string& folder, const std::optional<BatchShard>& shard) {
  const std::string name = shard ? "summary.shard-" + std::to_string(shard->index) + "-of-" +
                                       std::to_string(shard->count)
                                 : std::string("summary");
  return (fs::path(folder) / name).string();
}

void write_batch_summary(const std::string& stem, const BatchSummary& summary) {
  write_file_atomically(stem + ".csv", summary_csv(summary));
  write_file_atomically(stem + ".json", summary_json(summary).dump(1) + "\n");
}

BatchSummary read_batch_summary(const std::string& json_path) {
  const nlohmann::json j = batch_json::read_json_file(json_path);
  if (!j.is_object() || j.value("format", "") != kFormat) {
    throw InputError::in_file(json_path, std::string("not a batch summary (\"format\": \"") + kFormat + "\" expected)");
  }
  if (j.value("version", 0) != kVersion) {
    throw InputError::in_file(json_path, "summary version " + j.value("version", nlohmann::json(0)).dump() +
                                             " is not " + std::to_string(kVersion));
  }
  BatchSummary summary;
  if (j.contains("shard") && j["shard"].is_object()) {
    summary.shard = BatchShard{j["shard"].value("index", -1), j["shard"].value("count", 0)};
  }
  summary.method = j.value("method", "");
  if (!j.contains("takes") || !j["takes"].is_array()) throw InputError::in_file(json_path, "\"takes\" is not a list");
  for (std::size_t i = 0; i < j["takes"].size(); ++i) {
    summary.rows.push_back(batch_json::row_from_json(j["takes"][i], json_path + ": takes[" + std::to_string(i) + "]"));
  }
  return summary;
}

BatchSummary merge_batch_summaries(const std::string& folder) {
  const std::regex shard_name(R"(summary\.shard-(\d+)-of-(\d+)\.json)");
  std::map<int, std::string> files_by_index;
  std::set<int> counts;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, m, shard_name)) continue;
    counts.insert(std::stoi(m[2].str()));
    files_by_index[std::stoi(m[1].str())] = e.path().string();
  }
  if (ec) throw InputError::in_file(folder, "cannot be listed (" + ec.message() + ")");
  if (counts.empty()) throw InputError::in_file(folder, "holds no summary.shard-I-of-N.json to merge");
  if (counts.size() > 1) {
    throw InputError::in_file(folder, "holds shards of " + std::to_string(counts.size()) +
                                          " different counts (summary.shard-I-of-N.json with more than one N): "
                                          "remove the old run's files");
  }
  const int count = *counts.begin();
  std::string missing;
  for (int i = 0; i < count; ++i) {
    if (!files_by_index.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    throw InputError::in_file(folder, "shard(s) " + missing + " of " + std::to_string(count) +
                                          " have not written their summary yet");
  }
  BatchSummary merged;
  std::map<std::string, std::string> shard_of_take;
  for (const auto& [index, path] : files_by_index) {
    BatchSummary part = read_batch_summary(path);
    if (merged.method.empty()) merged.method = part.method;
    for (BatchRow& row : part.rows) {
      auto [it, fresh] = shard_of_take.emplace(row.take, path);
      if (!fresh) throw InputError::in_file(path, row.take + " is also in " + it->second);
      merged.rows.push_back(std::move(row));
    }
  }
  std::sort(merged.rows.begin(), merged.rows.end(),
            [](const BatchRow& a, const BatchRow& b) { return a.take < b.take; });
  write_batch_summary(summary_stem(folder, std::nullopt), merged);
  return merged;
}

}  // namespace labanseg
