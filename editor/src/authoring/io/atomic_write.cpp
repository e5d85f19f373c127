#include "labanseg/authoring/io/atomic_write.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

void write_file_atomically(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.filename().empty()) throw InputError::in_file(path, "not a file name");
  const fs::path folder = target.parent_path();
  std::error_code ec;
  if (!folder.empty() && !fs::is_directory(folder, ec)) {
    throw InputError::in_file(path, "folder '" + folder.string() + "' does not exist");
  }
  // Unique within this process (counter) and, in practice, across processes (clock ticks).
  static std::atomic<unsigned> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  const fs::path temporary =
      folder / ("." + target.filename().string() + ".tmp" + std::to_string(ticks) + "_" +
                std::to_string(counter.fetch_add(1)));

  std::FILE* file = std::fopen(temporary.string().c_str(), "wb");
  if (file == nullptr) throw InputError::in_file(path, "cannot create a file in its folder");
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    fs::remove(temporary, ec);
    throw InputError::in_file(path, "write failed (disk full?)");
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw InputError::in_file(path, "cannot replace the file: " + ec.message());
  }
}

}  // namespace labanseg
