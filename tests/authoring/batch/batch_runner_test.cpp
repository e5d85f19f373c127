// Running a batch: outputs mirrored under the folder, a bad take reported without stopping the
// others, up-to-date takes reused, changed ones redone; summaries written, read back, merged.
#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>

#include "labanseg/authoring/batch/batch_runner.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "test_data.h"

namespace fs = std::filesystem;
using namespace labanseg;

namespace {

BatchOptions velocity_options(const std::string& out_dir) {
  BatchOptions options;
  options.out_dir = out_dir;
  options.request.method = "velocity";
  options.request.params = resolve_params(*make_method("velocity"), {});
  options.program = "labanseg test";
  return options;
}

// A library: the synthetic sample, and a BVH cut off in its hierarchy.
fs::path make_library(const std::string& name) {
  const fs::path lib = fs::path(test::scratch_dir(name)) / "lib";
  fs::create_directories(lib / "sub");
  fs::copy_file(test::source_path("assets/takes/sample.bvh"), lib / "sample.bvh");
  const std::string sample = read_file_bytes(test::source_path("assets/takes/sample.bvh"));
  std::ofstream(lib / "sub" / "broken.bvh") << sample.substr(0, 400);
  return lib;
}

const BatchRow& row_named(const std::vector<BatchRow>& rows, const std::string& take) {
  for (const BatchRow& r : rows) {
    if (r.take == take) return r;
  }
  FAIL("no row for " << take);
  return rows.front();
}

}  // namespace

TEST_CASE("a batch writes each take's segments under the folder and reports the bad take") {
  const fs::path lib = make_library("batch_runner_basic");
  const std::string out = (lib.parent_path() / "out").string();
  const std::vector<BatchTake> takes = collect_batch_takes({lib.string()});
  REQUIRE(takes.size() == 2);
  std::vector<std::string> progress;
  const std::vector<BatchRow> rows =
      run_batch(takes, velocity_options(out), [&](const BatchRow& r, std::size_t n) { progress.push_back(r.take + " " + std::to_string(n)); });
  CHECK(progress.size() == 2);

  const BatchRow& good = row_named(rows, "lib/sample.bvh");
  CHECK(good.ok);
  CHECK(good.format == "BVH");
  CHECK(good.duration_s > 10.0);
  CHECK(good.segments > 0);
  CHECK_FALSE(good.reused);
  const SegmentsFile file = read_segments_file(batch_outputs(out, "lib/sample.bvh").segments);
  CHECK(static_cast<int>(file.segments.size()) == good.segments);
  CHECK(file.method == "velocity");

  const BatchRow& bad = row_named(rows, "lib/sub/broken.bvh");
  CHECK_FALSE(bad.ok);
  CHECK(bad.error.find("broken.bvh:") != std::string::npos);  // the file and its line
  CHECK(bad.error.find('\n') == std::string::npos);
  CHECK_FALSE(fs::exists(batch_outputs(out, "lib/sub/broken.bvh").record));
}

TEST_CASE("a rerun reuses up-to-date takes and redoes changed ones; jobs do not change outputs") {
  const fs::path lib = make_library("batch_runner_resume");
  const std::string out = (lib.parent_path() / "out").string();
  const std::vector<BatchTake> takes = collect_batch_takes({lib.string()});
  BatchOptions options = velocity_options(out);
  run_batch(takes, options);
  const BatchOutputs sample = batch_outputs(out, "lib/sample.bvh");
  const std::string first = read_file_bytes(sample.segments);

  SUBCASE("nothing changed: reused, and the failed take is tried again") {
    const std::vector<BatchRow> rows = run_batch(takes, options);
    CHECK(row_named(rows, "lib/sample.bvh").reused);
    CHECK(row_named(rows, "lib/sample.bvh").ok);
    CHECK_FALSE(row_named(rows, "lib/sub/broken.bvh").reused);
    CHECK_FALSE(row_named(rows, "lib/sub/broken.bvh").ok);
  }
  SUBCASE("other parameters, another program, a missing output, a touched take: redone") {
    BatchOptions changed = options;
    SUBCASE("parameters") { changed.request.params["peak_speed"] += 1.0; }
    SUBCASE("program") { changed.program = "labanseg rebuilt"; }
    SUBCASE("segments file deleted") { fs::remove(sample.segments); }
    SUBCASE("take touched") {
      fs::last_write_time(lib / "sample.bvh", fs::last_write_time(lib / "sample.bvh") + std::chrono::seconds(5));
    }
    const std::vector<BatchRow> rows = run_batch(takes, changed);
    CHECK_FALSE(row_named(rows, "lib/sample.bvh").reused);
    CHECK(row_named(rows, "lib/sample.bvh").ok);
  }
  SUBCASE("two jobs write the same segments") {
    const std::string out2 = (lib.parent_path() / "out2").string();
    BatchOptions two = velocity_options(out2);
    two.jobs = 2;
    const std::vector<BatchRow> rows = run_batch(takes, two);
    CHECK(row_named(rows, "lib/sample.bvh").ok);
    CHECK(read_file_bytes(batch_outputs(out2, "lib/sample.bvh").segments) == first);
  }
}

TEST_CASE("real takes of every format the loaders read, in one batch") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string out = test::scratch_dir("batch_runner_real");
  const std::vector<BatchTake> takes = collect_batch_takes(
      {test::data_path("cmu86/86_01.amc"), test::data_path("hdm05/HDM_dg_06-03_03_120.c3d"),
       test::data_path("bandai1/dataset-1_bow_active_001.bvh")});
  BatchOptions options = velocity_options(out);
  options.jobs = 2;
  const std::vector<BatchRow> rows = run_batch(takes, options);
  REQUIRE(rows.size() == 3);
  CHECK(row_named(rows, "86_01.amc").format == "ASF/AMC");  // the ASF beside it found
  CHECK(row_named(rows, "86_01.amc").duration_s == doctest::Approx(38.15).epsilon(0.01));
  CHECK(row_named(rows, "HDM_dg_06-03_03_120.c3d").format == "C3D");
  CHECK(row_named(rows, "dataset-1_bow_active_001.bvh").format == "BVH");
  for (const BatchRow& r : rows) {
    CAPTURE(r.take);
    CAPTURE(r.error);
    CHECK(r.ok);
    CHECK(read_segments_file(batch_outputs(out, r.take).segments).segments.size() ==
          static_cast<std::size_t>(r.segments));
  }
  CHECK(row_named(rows, "86_01.amc").segments >= 1);
}

TEST_CASE("summaries: written and read back; shards merged only when all are there, each take once") {
  const std::string dir = test::scratch_dir("batch_summary_merge");
  BatchRow a;
  a.take = "cmu/01.amc";
  a.format = "ASF/AMC";
  a.duration_s = 12.5;
  a.segments = 4;
  a.elements = {1, 2, 3, 4, 0, 1, 2, 0};
  a.seconds = 0.4;
  a.ok = true;
  BatchRow b;
  b.take = "bad, \"quoted\".bvh";
  b.error = "bad.bvh:3: expected ROOT";
  const auto write_shard = [&](int index, int count, std::vector<BatchRow> rows) {
    BatchSummary s;
    s.shard = BatchShard{index, count};
    s.method = "lma";
    s.rows = std::move(rows);
    write_batch_summary(summary_stem(dir, s.shard), s);
  };
  write_shard(1, 2, {a});
  const BatchSummary back = read_batch_summary(summary_stem(dir, BatchShard{1, 2}) + ".json");
  REQUIRE(back.rows.size() == 1);
  CHECK(back.rows[0].elements == a.elements);
  CHECK(back.shard->index == 1);
  CHECK_THROWS_WITH_AS(merge_batch_summaries(dir), doctest::Contains("shard(s) 0 of 2"), InputError);

  write_shard(0, 2, {b, a});
  CHECK_THROWS_WITH_AS(merge_batch_summaries(dir), doctest::Contains("cmu/01.amc is also in"), InputError);
  write_shard(0, 2, {b});
  const BatchSummary merged = merge_batch_summaries(dir);
  REQUIRE(merged.rows.size() == 2);
  CHECK(merged.rows[0].take == b.take);  // sorted by take
  CHECK_FALSE(merged.rows[0].ok);
  CHECK(batch_totals(merged.rows).failed == 1);
  const std::string csv = read_file_bytes(dir + "/summary.csv");
  CHECK(csv.find("\"bad, \"\"quoted\"\".bvh\",,0.000,0") != std::string::npos);
  CHECK(csv.find("cmu/01.amc,ASF/AMC,12.500,4,1,2,3,4,0,1,2,0,0.400,ok,,no") != std::string::npos);
  write_shard(0, 3, {b});
  CHECK_THROWS_WITH_AS(merge_batch_summaries(dir), doctest::Contains("different counts"), InputError);
}
