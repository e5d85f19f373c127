#include "cli_args.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg::cli {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& flags) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
        flags_seen_.push_back(a);
      } else if (i + 1 < argc) {
        values_[a] = argv[++i];
      } else {
        throw UsageError{"option " + a + " needs a value"};
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::flag(const std::string& name) const {
  return std::find(flags_seen_.begin(), flags_seen_.end(), name) != flags_seen_.end();
}

std::string Args::value(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

long long Args::integer(const std::string& name, long long fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const long long v = std::strtoll(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0') {
    throw UsageError{name + " expects a whole number, got '" + it->second + "'"};
  }
  return v;
}

std::uint64_t Args::seed(const std::string& name, std::uint64_t fallback) const {
  const long long v = integer(name, static_cast<long long>(fallback));
  if (v < 0) throw UsageError{name + " must be a whole number >= 0"};
  return static_cast<std::uint64_t>(v);
}

double Args::number(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0') {
    throw UsageError{name + " expects a number, got '" + it->second + "'"};
  }
  return v;
}

void Args::allow_only(const std::vector<std::string>& known) const {
  for (const auto& [name, value] : values_) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw UsageError{"unknown option " + name};
    }
  }
  for (const std::string& f : flags_seen_) {
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      throw UsageError{"unknown option " + f};
    }
  }
}

void make_parent_folder(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
    throw InputError::in_file(path,
                              "cannot create folder '" + folder.string() + "': " + ec.message());
}

}  // namespace labanseg::cli
