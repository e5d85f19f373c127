// Benchmark cases shared by `labanseg bench` and the `bench` target.
#pragma once

#include <string>

#include "labanseg/runtime/effort_model.h"

namespace labanseg::cli {

// The shared data folder as seen from the source tree (../shared/data), if it exists.
std::string default_bench_data_dir();
// Runs every case whose name contains `only` (all when empty); prints one line per case:
// "case  figure  target  ratio". Returns 0.
int run_bench_cases(const std::string& only, const std::string& data_dir);

// The model every benchmark runs: the trained default model when there is one, else random
// weights with the paper's sizes (the cost depends on the sizes, not on the weights). `which`
// receives the model's path or says it is synthetic.
EffortModel bench_effort_model(std::string& which);

}  // namespace labanseg::cli
