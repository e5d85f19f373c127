// The `labanseg` commands. Each returns the process exit code; errors are thrown
// (InputError for bad files, UsageError for a bad command line) and printed by main.
#pragma once

#include <string>

namespace labanseg::cli {

int run_info(int argc, char** argv);
int run_bench(int argc, char** argv);
int run_segment(int argc, char** argv);
int run_eval(int argc, char** argv);
int run_tune(int argc, char** argv);
int run_make_sample(int argc, char** argv);
int run_train(int argc, char** argv);
int run_effort(int argc, char** argv);
// Wall seconds of the default `labanseg train` run on DATA_DIR/perform-effort (load, selection,
// 121 x 4 nets x 20 restarts, 2 threads; the model is built, not written); < 0 when the
// corpus is missing. `labanseg bench --only effort_train` prints it (minutes: never by default).
double bench_effort_training(const std::string& data_dir);
int run_export(int argc, char** argv);
int run_chain(int argc, char** argv);
int run_batch(int argc, char** argv);
int run_stream_eval(int argc, char** argv);
int run_behaviours(int argc, char** argv);

}  // namespace labanseg::cli
