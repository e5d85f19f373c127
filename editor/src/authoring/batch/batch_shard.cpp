#include "labanseg/authoring/batch/batch_shard.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <numeric>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

namespace {

// A whole number >= 0 that fits an int, or nullopt.
std::optional<int> whole_number(const std::string& text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  return std::atoi(text.c_str());
}

int environment_number(const std::function<const char*(const char*)>& getenv, const char* name) {
  const char* value = getenv(name);
  const std::optional<int> n = whole_number(value == nullptr ? "" : value);
  if (!n) throw InputError(std::string(name) + "='" + (value ? value : "") + "' is not a whole number");
  return *n;
}

BatchShard checked(BatchShard shard, const std::string& what) {
  if (shard.count < 1) throw InputError(what + ": the shard count must be at least 1");
  if (shard.index < 0 || shard.index >= shard.count) {
    throw InputError(what + ": shard index " + std::to_string(shard.index) + " is outside 0.." +
                     std::to_string(shard.count - 1));
  }
  return shard;
}

}  // namespace

BatchShard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::optional<int> index = whole_number(text.substr(0, slash));
  const std::optional<int> count = slash == std::string::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!index || !count) throw InputError("--shard '" + text + "': expected I/N, e.g. 0/4 (I counts from 0)");
  return checked(BatchShard{*index, *count}, "--shard " + text);
}

std::optional<BatchShard> shard_from_environment(const std::function<const char*(const char*)>& getenv,
                                                 int completions) {
  if (getenv("SLURM_ARRAY_TASK_ID") != nullptr) {
    const int id = environment_number(getenv, "SLURM_ARRAY_TASK_ID");
    const int first = getenv("SLURM_ARRAY_TASK_MIN") != nullptr ? environment_number(getenv, "SLURM_ARRAY_TASK_MIN") : 0;
    const int count = environment_number(getenv, "SLURM_ARRAY_TASK_COUNT");
    return checked(BatchShard{id - first, count}, "Slurm array task");
  }
  if (getenv("JOB_COMPLETION_INDEX") != nullptr) {
    const int index = environment_number(getenv, "JOB_COMPLETION_INDEX");
    if (completions < 1) {
      throw InputError("JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job): give the Job's completions "
                       "with --shard-count N");
    }
    return checked(BatchShard{index, completions}, "Kubernetes Indexed Job");
  }
  return std::nullopt;
}

std::vector<std::size_t> shard_takes(const std::vector<BatchTake>& takes, BatchShard shard) {
  std::vector<std::size_t> by_size(takes.size());
  std::iota(by_size.begin(), by_size.end(), std::size_t{0});
  std::stable_sort(by_size.begin(), by_size.end(), [&](std::size_t a, std::size_t b) {
    if (takes[a].bytes != takes[b].bytes) return takes[a].bytes > takes[b].bytes;
    return takes[a].relative < takes[b].relative;
  });
  std::vector<std::uintmax_t> load(static_cast<std::size_t>(shard.count), 0);
  std::vector<std::size_t> mine;
  for (std::size_t t : by_size) {
    const std::size_t lightest =
        static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[lightest] += std::max<std::uintmax_t>(takes[t].bytes, 1);  // empty files still count once
    if (lightest == static_cast<std::size_t>(shard.index)) mine.push_back(t);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

}  // namespace labanseg
