#include "recent_files.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {

namespace fs = std::filesystem;

std::string RecentFiles::file_path() {
  fs::path dir;
  if (const char* d = std::getenv("LABANSEG_CONFIG_DIR"); d != nullptr && *d != '\0') {
    dir = d;
  } else if (const char* x = std::getenv("XDG_CONFIG_HOME"); x != nullptr && *x != '\0') {
    dir = fs::path(x) / "labanseg";
  } else if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    dir = fs::path(h) / ".config" / "labanseg";
  } else {
    dir = fs::temp_directory_path() / "labanseg";
  }
  return (dir / "recent.json").string();
}

void RecentFiles::load() {
  paths_.clear();
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file_bytes(file_path(), 1 << 20));
    for (const auto& p : j.at("recent")) {
      if (p.is_string() && paths_.size() < kMax) paths_.push_back(p.get<std::string>());
    }
  } catch (const std::exception&) {
    paths_.clear();
  }
}

void RecentFiles::add(const std::string& path) {
  std::error_code ec;
  const std::string abs = fs::absolute(path, ec).lexically_normal().string();
  paths_.erase(std::remove(paths_.begin(), paths_.end(), abs), paths_.end());
  paths_.insert(paths_.begin(), abs);
  if (paths_.size() > kMax) paths_.resize(kMax);
  save();
}

void RecentFiles::clear() {
  paths_.clear();
  save();
}

void RecentFiles::save() const {
  try {
    std::error_code ec;
    fs::create_directories(fs::path(file_path()).parent_path(), ec);
    write_file_atomically(file_path(), nlohmann::json{{"recent", paths_}}.dump(1));
  } catch (const std::exception&) {
  }
}

}  // namespace labanseg
