#include "labanseg/authoring/batch/batch_runner.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "labanseg/authoring/io/input_error.h"

namespace fs = std::filesystem;

namespace labanseg {

namespace {

// One line: an error message's first line, without the trailing newline.
std::string one_line(const std::string& message) {
  const std::size_t end = message.find_first_of("\r\n");
  return end == std::string::npos ? message : message.substr(0, end);
}

BatchStamp stamp_for(const BatchTake& take, const BatchOptions& options) {
  BatchStamp stamp;
  stamp.program = options.program;
  stamp.method = options.request.method;
  stamp.parameters = options.request.params;
  stamp.model = method_needs_effort_model(options.request.method) ? options.model_digest : "";
  stamp.roles = options.roles_digest;
  stamp.heatmap = options.heatmaps;
  stamp_take_file(take.path, stamp);
  return stamp;
}

std::vector<std::string> expected_outputs(const BatchOutputs& out, bool heatmaps) {
  std::vector<std::string> files{out.segments};
  if (heatmaps) files.push_back(out.heatmap);
  return files;
}

// Segments one take and writes its outputs, then its record. Throws InputError (or anything
// the loaders throw) for a take that fails.
BatchRow run_take(const BatchTake& take, const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const BatchOutputs out = batch_outputs(options.out_dir, take.relative);
  const BatchStamp stamp = stamp_for(take, options);
  if (std::optional<BatchRow> reused = up_to_date_row(out.record, stamp, expected_outputs(out, options.heatmaps))) {
    return *reused;
  }
  std::error_code ec;
  fs::create_directories(fs::path(out.segments).parent_path(), ec);
  if (ec) throw InputError::in_file(fs::path(out.segments).parent_path().string(), "cannot be created (" + ec.message() + ")");
  fs::remove(out.record, ec);  // outputs about to change: the old record no longer vouches for them

  TakeSegmentationRequest request = options.request;
  request.take_path = take.path;
  const TakeSegmentation result = segment_take(request);
  write_segments_file(out.segments, result.file);
  if (options.heatmaps) write_take_heatmap(out.heatmap, request, result);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BatchRow row = summary_row(take.relative, format_name(result.take.format), result.take.duration_s(), result.file, seconds);
  write_batch_record(out.record, stamp, row);
  return row;
}

}  // namespace

BatchOutputs batch_outputs(const std::string& out_dir, const std::string& relative) {
  const std::string base = (fs::path(out_dir) / fs::path(relative)).string();
  return BatchOutputs{base + ".segments.json", base + ".heatmap.png", base + ".batch.json"};
}

std::vector<BatchRow> run_batch(const std::vector<BatchTake>& takes, const BatchOptions& options,
                                const BatchProgress& progress) {
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw InputError::in_file(options.out_dir, "cannot be created (" + ec.message() + ")");

  std::vector<BatchRow> rows(takes.size());
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  std::size_t finished = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < takes.size(); i = next++) {
      const auto start = std::chrono::steady_clock::now();
      BatchRow row;
      try {
        row = run_take(takes[i], options);
      } catch (const std::bad_alloc&) {
        row.error = "out of memory";
      } catch (const std::exception& e) {
        row.error = one_line(e.what());
      }
      if (!row.ok) {
        row.take = takes[i].relative;
        row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (row.error.empty()) row.error = "failed";
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      rows[i] = row;
      ++finished;
      if (progress) progress(rows[i], finished);
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(takes.size(), 1))));
  std::vector<std::thread> workers;
  for (int j = 1; j < jobs; ++j) workers.emplace_back(worker);
  worker();
  for (std::thread& t : workers) t.join();
  return rows;
}

}  // namespace labanseg
