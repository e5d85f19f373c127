// What a take's batch outputs were made from, kept beside them (OUT/TAKE.batch.json), so that a
// rerun (a killed run resumed, a shard restarted) skips the takes that are up to date and
// redoes the rest. The record is written last, after every output was renamed into place: a
// take killed half way has no record and is redone.
//
//   {"format": "labanseg-batch-record", "version": 1,
//    "stamp": {"program": "labanseg 0.1.0 ...", "method": "lma", "parameters": {...},
//              "model": "fnv1a64:...", "roles": "", "take_bytes": 123, "take_mtime_ns": ...,
//              "heatmap": false},
//    "row": {...the summary row...}}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "labanseg/authoring/batch/batch_summary.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

struct BatchStamp {
  std::string program;      // the program's version and build (a rebuilt labanseg redoes all)
  std::string method;
  MethodParams parameters;  // resolved
  std::string model;        // file_digest() of the Effort model; empty for methods without one
  std::string roles;        // file_digest() of the role-map file; empty when roles are detected
  std::uintmax_t take_bytes = 0;
  std::int64_t take_mtime_ns = 0;  // the take file's modification time
  bool heatmap = false;            // the outputs include the heatmap PNG

  bool operator==(const BatchStamp& o) const;
  bool operator!=(const BatchStamp& o) const { return !(*this == o); }
};

// "fnv1a64:" + 16 hex digits of the file's bytes. Throws InputError when it cannot be read.
std::string file_digest(const std::string& path);

// The take file's size and modification time (InputError when it cannot be read).
void stamp_take_file(const std::string& path, BatchStamp& stamp);

// The record's row when the record exists, parses, holds `stamp`, and every file of
// `outputs` exists; otherwise nothing (the take is to be redone).
std::optional<BatchRow> up_to_date_row(const std::string& record_path, const BatchStamp& stamp,
                                       const std::vector<std::string>& outputs);

// Writes the record atomically. Throws InputError when it cannot.
void write_batch_record(const std::string& record_path, const BatchStamp& stamp, const BatchRow& row);

}  // namespace labanseg
