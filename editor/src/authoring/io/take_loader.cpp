#include "labanseg/authoring/io/take_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "labanseg/authoring/io/asf_amc_loader.h"
#include "labanseg/authoring/io/bvh_loader.h"
#include "labanseg/authoring/io/c3d_loader.h"
#include "labanseg/authoring/io/fbx_loader.h"
#include "labanseg/authoring/io/gltf_loader.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The .asf beside an .amc: the one whose name the .amc's name starts with, up to a separator
// (86_01.amc -> 86.asf, HDM_dg_06-03_03_120.amc -> HDM_dg.asf; the longest such name when
// several do); else the only .asf in the folder.
std::string find_asf_for(const std::string& amc_path) {
  const fs::path amc(amc_path);
  const std::string stem = amc.stem().string();
  const fs::path folder = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
  std::vector<fs::path> found;
  fs::path named;  // the longest .asf name that the .amc's name starts with
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (lower_extension(entry.path().string()) != ".asf") continue;
    found.push_back(entry.path());
    const std::string subject = entry.path().stem().string();
    const bool starts = stem.size() > subject.size() && stem.compare(0, subject.size(), subject) == 0 &&
                        !std::isalnum(static_cast<unsigned char>(stem[subject.size()]));
    if (starts && subject.size() > named.stem().string().size()) named = entry.path();
  }
  if (!named.empty()) return named.string();
  if (found.size() == 1) return found.front().string();
  throw InputError::in_file(amc_path, found.empty()
      ? "no .asf skeleton beside this .amc (give one with --asf FILE)"
      : "several .asf files beside this .amc and none its name starts with; choose one with --asf FILE");
}

}  // namespace

const std::vector<std::string>& take_extensions() {
  static const std::vector<std::string> extensions = {".bvh",  ".amc", ".c3d",
                                                      ".gltf", ".glb", ".fbx"};
  return extensions;
}

std::string take_extensions_text() {
  std::string text;
  for (const std::string& e : take_extensions()) text += (text.empty() ? "" : ", ") + e;
  return text;
}

bool is_take_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  const std::vector<std::string>& known = take_extensions();
  return std::find(known.begin(), known.end(), ext) != known.end();
}

std::string read_file_bytes(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError::in_file(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(path, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError::in_file(path, "cannot read file size");
  if (static_cast<std::uint64_t>(size) > max_bytes) {
    throw InputError::in_file(path, "file is " + std::to_string(size) + " bytes, larger than the " +
                                        std::to_string(max_bytes) + " allowed");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (!in) throw InputError::in_file(path, "read error");
  return bytes;
}

Take load_take(const std::string& path, const LoadOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == ".bvh") return load_bvh(path);
  if (ext == ".amc") {
    const std::string asf = options.asf_path.empty() ? find_asf_for(path) : options.asf_path;
    return load_asf_amc(asf, path);
  }
  if (ext == ".asf") {
    throw InputError::in_file(path, "an .asf holds only a skeleton: open the .amc motion file");
  }
  if (ext == ".c3d") return load_c3d(path);
  if (ext == ".gltf" || ext == ".glb") return load_gltf(path, options.animation);
  if (ext == ".fbx") return load_fbx(path, options.animation);
  throw InputError::in_file(path, "unknown take format '" + ext + "' (expected " + take_extensions_text() + ")");
}

}  // namespace labanseg
