// What `labanseg batch` shows while it runs (stderr): on a terminal, one bar redrawn in place
// (takes done, rate, ETA) with failed takes printed above it; otherwise (a cluster job's log
// file) one plain line per take.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>

#include "labanseg/authoring/batch/batch_summary.h"

namespace labanseg::cli {

class BatchProgressPrinter {
 public:
  BatchProgressPrinter(std::size_t total, bool terminal, std::FILE* out = stderr);
  void take_finished(const BatchRow& row, std::size_t finished);
  void finish();  // ends the bar's line (terminal)

 private:
  void draw_bar(std::size_t finished);

  std::size_t total_;
  bool terminal_;
  std::FILE* out_;
  std::size_t redone_ = 0;  // takes this run segmented (rate and ETA count these, not reused ones)
  std::chrono::steady_clock::time_point start_;
};

}  // namespace labanseg::cli
