// A batch's summary: one row per take (DIR/summary.csv and DIR/summary.json; a shard writes
// DIR/summary.shard-I-of-N.*, and merge_batch_summaries() joins the shards' files).
//
//   summary.json: {"format": "labanseg-batch-summary", "version": 1,
//                  "shard": {"index": 0, "count": 3} | null, "method": "lma",
//                  "takes": [{"take": "cmu86/86_01.amc", "format": "ASF/AMC", "duration_s": 39.9,
//                             "segments": 15, "elements": {"indirect": 2, "direct": 5, ...},
//                             "seconds": 1.2, "status": "ok", "error": "", "reused": false}],
//                  "totals": {"takes": 1, "ok": 1, "failed": 0, "reused": 0, "segments": 15}}
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "labanseg/authoring/batch/batch_shard.h"
#include "labanseg/authoring/segmentation/segments_file.h"

namespace labanseg {

// The Effort elements a summary counts: both non-neutral elements of each factor, factor-major
// (indirect, direct, sustained, sudden, light, strong, free, bound).
constexpr int kSummaryElementCount = 2 * kEffortFactorCount;
const char* summary_element_name(int column);

struct BatchRow {
  std::string take;        // BatchTake::relative
  std::string format;      // format_name() of the take; empty when it could not be read
  double duration_s = 0.0; // the take's length
  int segments = 0;
  // Segments whose winning element (winning_element()) is each of the kSummaryElementCount.
  std::array<int, kSummaryElementCount> elements{};
  double seconds = 0.0;    // wall time of the run that made the outputs (segmenting and writing)
  bool ok = false;
  std::string error;       // one line, when !ok
  bool reused = false;     // the outputs were up to date; this run did not redo them
};

// The row of a take whose segments are `file`.
BatchRow summary_row(const std::string& take, const std::string& format, double duration_s,
                     const SegmentsFile& file, double seconds);

struct BatchSummary {
  std::optional<BatchShard> shard;  // the shard that wrote it; none for a whole or merged batch
  std::string method;
  std::vector<BatchRow> rows;       // sorted by take
};

// Totals over the rows, for the last line a batch prints.
struct BatchTotals {
  int takes = 0, ok = 0, failed = 0, reused = 0, segments = 0;
};
BatchTotals batch_totals(const std::vector<BatchRow>& rows);

// Summary file names in `folder`: "summary" or "summary.shard-I-of-N", plus ".csv"/".json".
std::string summary_stem(const std::string& folder, const std::optional<BatchShard>& shard);

// Writes STEM.csv (a header line, then one line per row; the error quoted as CSV quotes) and
// STEM.json atomically. Throws InputError when a file cannot be written.
void write_batch_summary(const std::string& stem, const BatchSummary& summary);
// Reads a summary.json. Throws InputError ("PATH: ...") naming what is malformed.
BatchSummary read_batch_summary(const std::string& json_path);

// `labanseg batch --merge DIR`: reads every DIR/summary.shard-I-of-N.json, checks that they are
// shards 0..N-1 of one N with no take in two of them, and writes DIR/summary.{csv,json} with all
// rows sorted by take. Returns the merged summary. Throws InputError naming the missing shards,
// a second count, or a take listed twice.
BatchSummary merge_batch_summaries(const std::string& folder);

}  // namespace labanseg
