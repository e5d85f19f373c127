// Which takes a batch finds (folders, manifests, duplicates) and how shards deal them.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <doctest/doctest.h>

#include "labanseg/authoring/batch/batch_inputs.h"
#include "labanseg/authoring/batch/batch_shard.h"
#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

namespace fs = std::filesystem;
using namespace labanseg;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::vector<std::string> relatives(const std::vector<BatchTake>& takes) {
  std::vector<std::string> out;
  for (const BatchTake& t : takes) out.push_back(t.relative);
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a folder yields every take format under it, recursively, and no skeleton or hidden file") {
  const fs::path root = test::scratch_dir("batch_inputs_folder");
  const fs::path lib = root / "lib";
  for (const char* f : {"a.bvh", "sub/b.AMC", "sub/86.asf", "sub/deeper/c.c3d", "d.glb", "e.gltf", "notes.txt",
                        ".hidden/x.bvh", ".y.bvh"}) {
    write_text(lib / f, "x");
  }
  std::vector<std::string> notes;
  const std::vector<BatchTake> takes = collect_batch_takes({lib.string()}, &notes);
  CHECK(relatives(takes) == std::vector<std::string>{"lib/a.bvh", "lib/d.glb", "lib/e.gltf", "lib/sub/b.AMC",
                                                     "lib/sub/deeper/c.c3d"});
  CHECK(notes.empty());
  CHECK(takes[0].bytes == 1);
  // A trailing slash names the same folder.
  CHECK(relatives(collect_batch_takes({lib.string() + "/"})) == relatives(takes));
}

TEST_CASE("a manifest lists takes and folders relative to itself; a take listed twice is segmented once") {
  const fs::path root = test::scratch_dir("batch_inputs_manifest");
  write_text(root / "cmu/01.bvh", "x");
  write_text(root / "cmu/02.bvh", "x");
  write_text(root / "other/03.c3d", "x");
  write_text(root / "list/takes.txt", "# library\n\n  ../cmu/01.bvh  \n../other\n../cmu/01.bvh\n");
  std::vector<std::string> notes;
  const std::vector<BatchTake> takes = collect_batch_takes({(root / "list/takes.txt").string()}, &notes);
  CHECK(relatives(takes) == std::vector<std::string>{"cmu/01.bvh", "other/03.c3d"});
  REQUIRE(notes.size() == 1);
  CHECK(notes[0].find("listed twice") != std::string::npos);
  // A file given directly is named by its file name.
  CHECK(relatives(collect_batch_takes({(root / "cmu/02.bvh").string()})) == std::vector<std::string>{"02.bvh"});
}

TEST_CASE("bad inputs are named: a missing path, a manifest line, two takes writing one output") {
  const fs::path root = test::scratch_dir("batch_inputs_errors");
  CHECK(error_of([&] { collect_batch_takes({(root / "nothing").string()}); }).find("no such file or folder") !=
        std::string::npos);
  write_text(root / "takes.txt", "a.bvh\nmissing.bvh\n");
  write_text(root / "a.bvh", "x");
  const std::string line_error = error_of([&] { collect_batch_takes({(root / "takes.txt").string()}); });
  CHECK(line_error.find("takes.txt:2: missing.bvh: no such file or folder") != std::string::npos);
  write_text(root / "notes.md", "x");
  write_text(root / "bad.txt", "notes.md\n");
  CHECK(error_of([&] { collect_batch_takes({(root / "bad.txt").string()}); }).find("bad.txt:1: notes.md: not a take") !=
        std::string::npos);
  write_text(root / "x/a.bvh", "y");
  CHECK(error_of([&] { collect_batch_takes({(root / "a.bvh").string(), (root / "x/a.bvh").string()}); })
            .find("would both write a.bvh") != std::string::npos);
}

TEST_CASE("shards: every take in exactly one shard, bytes balanced, the same deal whatever the count") {
  std::vector<BatchTake> takes;
  for (int i = 0; i < 97; ++i) {
    BatchTake t;
    t.relative = "take_" + std::to_string(1000 + i) + ".bvh";
    t.bytes = static_cast<std::uintmax_t>(1000 + (i * 7919) % 50000);  // sizes spread 1-51 kB
    takes.push_back(t);
  }
  for (int count : {1, 2, 3, 7, 97, 200}) {
    CAPTURE(count);
    std::map<std::size_t, int> seen;
    std::vector<std::uintmax_t> bytes;
    for (int s = 0; s < count; ++s) {
      const std::vector<std::size_t> mine = shard_takes(takes, BatchShard{s, count});
      CHECK(std::is_sorted(mine.begin(), mine.end()));
      std::uintmax_t total = 0;
      for (std::size_t t : mine) {
        ++seen[t];
        total += takes[t].bytes;
      }
      bytes.push_back(total);
      // Computed twice: the same deal (every machine computes it on its own).
      CHECK(shard_takes(takes, BatchShard{s, count}) == mine);
    }
    CHECK(seen.size() == takes.size());
    for (const auto& [t, n] : seen) CHECK(n == 1);
    if (count <= 7) {
      const auto [lo, hi] = std::minmax_element(bytes.begin(), bytes.end());
      CHECK(static_cast<double>(*hi - *lo) <= 51000.0);  // within one take's size of each other
    }
  }
}

TEST_CASE("the shard from a command line or a scheduler's environment") {
  CHECK(parse_shard("2/5").index == 2);
  CHECK(parse_shard("2/5").count == 5);
  CHECK(error_of([] { parse_shard("5/5"); }).find("outside 0..4") != std::string::npos);
  CHECK(error_of([] { parse_shard("1-5"); }).find("expected I/N") != std::string::npos);
  CHECK(error_of([] { parse_shard("a/5"); }).find("expected I/N") != std::string::npos);

  std::map<std::string, std::string> env;
  auto getenv = [&env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  CHECK_FALSE(shard_from_environment(getenv, 0).has_value());
  env = {{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};  // --array=1-4
  const std::optional<BatchShard> slurm = shard_from_environment(getenv, 0);
  REQUIRE(slurm.has_value());
  CHECK(slurm->index == 3);
  CHECK(slurm->count == 4);
  env = {{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
  CHECK(error_of([&] { shard_from_environment(getenv, 0); }).find("SLURM_ARRAY_TASK_ID='x'") != std::string::npos);
  env = {{"JOB_COMPLETION_INDEX", "2"}};
  CHECK(error_of([&] { shard_from_environment(getenv, 0); }).find("--shard-count") != std::string::npos);
  const std::optional<BatchShard> k8s = shard_from_environment(getenv, 3);
  REQUIRE(k8s.has_value());
  CHECK(k8s->index == 2);
  CHECK(k8s->count == 3);
  CHECK(error_of([&] { shard_from_environment(getenv, 2); }).find("outside 0..1") != std::string::npos);
}
