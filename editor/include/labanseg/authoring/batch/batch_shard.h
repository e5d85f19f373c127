// Which takes of a batch one machine runs: shard I of N (0 <= I < N). Every machine lists the
// same inputs, and the rule below gives each take to exactly one shard, so the union of the N
// shards is the whole batch with no take twice, whatever order the shards run in.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "labanseg/authoring/batch/batch_inputs.h"

namespace labanseg {

struct BatchShard {
  int index = 0;  // 0-based
  int count = 1;
};

// "I/N" (0 <= I < N, N >= 1). Throws InputError naming what is wrong.
BatchShard parse_shard(const std::string& text);

// The shard a scheduler's environment names, when it names one:
//   Slurm array jobs: SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN (0 when unset) of
//     SLURM_ARRAY_TASK_COUNT;
//   Kubernetes Indexed Jobs: JOB_COMPLETION_INDEX of `completions` (the Job's completions:
//     Kubernetes does not export the count, so the command line gives it; 0 = not given).
// `getenv` reads a variable (nullptr when unset). Throws InputError for values that are not
// whole numbers, an index outside 0..N-1, or JOB_COMPLETION_INDEX without `completions`.
std::optional<BatchShard> shard_from_environment(const std::function<const char*(const char*)>& getenv,
                                                 int completions);

// The indices (into `takes`, which collect_batch_takes sorted by relative path) of the takes of
// `shard`, in that order. The rule balances bytes: takes are dealt largest first (ties by
// relative path) to the shard holding the fewest bytes so far (ties to the lowest index), a
// greedy "longest processing time first" deal. It depends only on the takes' relative paths
// and sizes, so every machine computes the same deal.
std::vector<std::size_t> shard_takes(const std::vector<BatchTake>& takes, BatchShard shard);

}  // namespace labanseg
