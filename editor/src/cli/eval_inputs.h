// Command-line inputs shared by `labanseg eval` and `labanseg tune`: options that take a list
// of files (TAKE... --truth CSV... --behaviours CSV... --params FILE...), the takes with their
// truth, and the --method list.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cli_args.h"
#include "labanseg/authoring/evaluation/benchmark_suite.h"
#include "labanseg/authoring/evaluation/evaluation.h"

namespace labanseg::cli {

// argv with the list options taken out. Each list option takes every following argument up
// to the next one that starts with "--"; it may be given more than once (the lists join).
class ListArgs {
 public:
  ListArgs(int argc, char** argv, int first, const std::vector<std::string>& list_options);
  // The remaining arguments, for Args(argc(), argv(), 0, flags).
  int argc() const { return static_cast<int>(pointers_.size()); }
  char** argv() { return pointers_.data(); }
  // The values given to `option` (empty when absent).
  std::vector<std::string> list(const std::string& option) const;
  bool has(const std::string& option) const { return lists_.count(option) != 0; }

 private:
  std::vector<std::string> rest_;
  std::vector<char*> pointers_;
  std::map<std::string, std::vector<std::string>> lists_;
};

// Loads every take with its truth: `truth[i]` belongs to `takes[i]`, as does `behaviours[i]`
// when given ("-" for a take without behaviour truth). `roles_path` (--roles FILE.json, may be
// empty) applies to every take: one role map for takes that share a skeleton's names. Throws
// UsageError when the counts differ, InputError from the readers.
std::vector<EvalTake> load_eval_takes(const std::vector<std::string>& takes,
                                      const std::vector<std::string>& truth,
                                      const std::vector<std::string>& behaviours,
                                      const std::string& roles_path = "");

// The sources of --suite FILE a command works on (benchmark_suite.h): with --source NAME that
// source alone (tuned or not); with --hold-out NAME every tuned source but that one; else every
// tuned source (`tuned_only`) or every source. UsageError when --source or --hold-out is given
// without --suite, or both are given.
std::vector<LoadedSource> suite_sources(const Args& args, bool tuned_only);

// "all" -> every registered method; "velocity,kcs" -> those. Throws UsageError naming the
// known methods for an unknown one.
std::vector<std::string> parse_method_list(const std::string& text);

// --tolerance S (default 0.5 s): UsageError unless 0 < S <= 10.
double tolerance_option(const Args& args);

// The Effort model and threads of --model FILE and --threads N. The model is read when
// --model is given or when one of `methods` is an LMA method ("lma", "lma-paper": they need
// it; the default model path then applies); otherwise context.effort_model stays null.
// `storage` owns the model. Throws InputError for an unreadable model, UsageError for a bad
// --threads (1..256, default 1).
MethodContext method_context(const Args& args, const std::vector<std::string>& methods,
                             EffortModel& storage);

}  // namespace labanseg::cli
