// Runs a batch: every take through segment_take(), its outputs under the batch folder
// (mirroring the input tree), K takes at once. One bad take is a failed row with its one-line
// error; it never stops the others.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "labanseg/authoring/batch/batch_inputs.h"
#include "labanseg/authoring/batch/batch_record.h"
#include "labanseg/authoring/batch/batch_summary.h"
#include "labanseg/authoring/segmentation/take_segmentation.h"

namespace labanseg {

// Where a take's outputs go: OUT/RELATIVE + ".segments.json" / ".heatmap.png" / ".batch.json"
// (the take's extension kept, so 86_01.amc and 86_01.c3d of one folder do not collide).
struct BatchOutputs {
  std::string segments, heatmap, record;
};
BatchOutputs batch_outputs(const std::string& out_dir, const std::string& relative);

struct BatchOptions {
  std::string out_dir;
  // Every field but take_path: the method, resolved parameters, model, roles file, and the
  // threads of one take's segmentation.
  TakeSegmentationRequest request;
  std::string program;       // BatchStamp::program
  std::string model_digest;  // file_digest() of the model file; empty without one
  std::string roles_digest;  // file_digest() of the roles file; empty without one
  bool heatmaps = false;
  int jobs = 1;              // takes segmented at once
};

// Called once per take as it finishes (from the worker that ran it; calls never overlap), with
// the number of takes finished so far.
using BatchProgress = std::function<void(const BatchRow& row, std::size_t finished)>;

// Segments `takes` (or reuses their up-to-date outputs) and returns their rows in the order
// of `takes`. Throws nothing for a take's failure; InputError only when the batch folder
// cannot be created.
std::vector<BatchRow> run_batch(const std::vector<BatchTake>& takes, const BatchOptions& options,
                                const BatchProgress& progress = {});

}  // namespace labanseg
