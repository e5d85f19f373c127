// Command-line parsing, and the output folders, shared by every `labanseg` command.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace labanseg::cli {

// Thrown for a bad command line; main prints "labanseg CMD: message" and exits 2.
struct UsageError {
  std::string message;
};

class Args {
 public:
  // `flags` are options without a value (e.g. "--json"); every other "--name" takes a value.
  Args(int argc, char** argv, int first, const std::vector<std::string>& flags);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const;
  // Value of "--name", or `fallback` when absent.
  std::string value(const std::string& name, const std::string& fallback = "") const;
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // Integer/double values; throw UsageError when present but not a number.
  long long integer(const std::string& name, long long fallback) const;
  double number(const std::string& name, double fallback) const;
  // A random seed: a whole number >= 0 (UsageError otherwise), `fallback` when absent.
  std::uint64_t seed(const std::string& name, std::uint64_t fallback) const;
  // Throws UsageError for any option not in `known` (so typos are not ignored).
  void allow_only(const std::vector<std::string>& known) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> flags_seen_;
};

// Creates the folder that will hold the output file `path` (nothing when it is the current
// folder); InputError naming `path` when it cannot.
void make_parent_folder(const std::string& path);

}  // namespace labanseg::cli
