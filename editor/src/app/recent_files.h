// The editor's recent files (takes and projects), newest first, kept in a small JSON file:
// $LABANSEG_CONFIG_DIR/recent.json, else $XDG_CONFIG_HOME/labanseg, else ~/.config/labanseg.
#pragma once

#include <string>
#include <vector>

namespace labanseg {

class RecentFiles {
 public:
  static constexpr std::size_t kMax = 10;

  // Reads the list; a missing or unreadable file gives an empty list (never throws).
  void load();
  // Moves `path` (made absolute) to the front and writes the list atomically; write errors
  // are ignored (the list is a convenience).
  void add(const std::string& path);
  const std::vector<std::string>& paths() const { return paths_; }
  void clear();
  static std::string file_path();

 private:
  void save() const;
  std::vector<std::string> paths_;
};

}  // namespace labanseg
