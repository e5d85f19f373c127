#include "labanseg/authoring/batch/batch_inputs.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace fs = std::filesystem;

namespace labanseg {

namespace {

bool is_hidden(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > 1 && name[0] == '.' && name != "..";
}

// `p` as an output path: '/'-separated, no root, no "." or ".." parts.
std::string output_relative(const fs::path& p) {
  std::string out;
  for (const fs::path& part : p.lexically_normal().relative_path()) {
    const std::string s = part.string();
    if (s.empty() || s == "." || s == "..") continue;
    out += (out.empty() ? "" : "/") + s;
  }
  return out;
}

class TakeCollector {
 public:
  explicit TakeCollector(std::vector<std::string>* notes) : notes_(notes) {}

  // A take file or a folder at `path`; `relative` names it under the output folder.
  // `where` prefixes errors (the input, or "MANIFEST:LINE").
  void add(const fs::path& path, const std::string& relative, const std::string& where) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw InputError(where + ": no such file or folder");
    if (fs::is_directory(status)) {
      add_folder(path, relative, where);
    } else if (is_take_extension(path.string())) {
      add_file(path, relative);
    } else {
      throw InputError(where + ": not a take file (" + take_extensions_text() + ") or a folder");
    }
  }

  void add_manifest(const fs::path& manifest) {
    std::ifstream in(manifest);
    if (!in) throw InputError(manifest.string() + ": cannot be opened");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
      std::size_t first = 0;
      while (first < line.size() && std::isspace(static_cast<unsigned char>(line[first]))) ++first;
      line.erase(0, first);
      if (line.empty() || line[0] == '#') continue;
      const fs::path entry(line);
      const fs::path path = entry.is_absolute() ? entry : manifest.parent_path() / entry;
      add(path, output_relative(entry), manifest.string() + ":" + std::to_string(number) + ": " + line);
    }
  }

  std::vector<BatchTake> takes() && {
    std::vector<BatchTake> out;
    for (auto& [relative, take] : by_relative_) out.push_back(std::move(take));
    return out;  // sorted by relative: a std::map's order
  }

 private:
  void add_folder(const fs::path& folder, const std::string& relative, const std::string& where) {
    std::error_code ec;
    fs::recursive_directory_iterator it(folder, fs::directory_options::follow_directory_symlink, ec);
    if (ec) throw InputError(where + ": cannot be listed (" + ec.message() + ")");
    for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) throw InputError(where + ": cannot be listed (" + ec.message() + ")");
      if (is_hidden(it->path())) {
        if (it->is_directory()) it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file() || !is_take_extension(it->path().string())) continue;
      const std::string under = output_relative(it->path().lexically_relative(folder));
      add_file(it->path(), relative.empty() ? under : relative + "/" + under);
    }
  }

  void add_file(const fs::path& path, const std::string& relative) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    const std::string identity = ec ? path.lexically_normal().string() : canonical.string();
    auto seen = relative_of_.find(identity);
    if (seen != relative_of_.end()) {
      if (notes_ != nullptr) notes_->push_back(path.string() + ": listed twice; segmented once");
      return;
    }
    auto clash = by_relative_.find(relative);
    if (clash != by_relative_.end()) {
      throw InputError(path.string() + " and " + clash->second.path + " would both write " + relative +
                       "; give them different folders");
    }
    BatchTake take;
    take.path = path.string();
    take.relative = relative;
    take.bytes = fs::file_size(path, ec);
    if (ec) take.bytes = 0;
    relative_of_.emplace(identity, relative);
    by_relative_.emplace(relative, std::move(take));
  }

  std::vector<std::string>* notes_;
  std::map<std::string, std::string> relative_of_;  // canonical path -> relative
  std::map<std::string, BatchTake> by_relative_;
};

}  // namespace

std::vector<BatchTake> collect_batch_takes(const std::vector<std::string>& inputs, std::vector<std::string>* notes) {
  TakeCollector collector(notes);
  for (const std::string& input : inputs) {
    const fs::path path(input);
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      // The folder's own name heads its outputs ("data/cmu86/" -> "cmu86/86_01.json").
      const fs::path named = path.lexically_normal();
      std::string name = (named.has_filename() ? named : named.parent_path()).filename().string();
      if (name == "." || name == "..") name = fs::weakly_canonical(path, ec).filename().string();
      collector.add(path, name, input);
    } else if (fs::exists(path, ec) && !is_take_extension(input)) {
      collector.add_manifest(path);
    } else {
      collector.add(path, path.filename().string(), input);
    }
  }
  return std::move(collector).takes();
}

}  // namespace labanseg
