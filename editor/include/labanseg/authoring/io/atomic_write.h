// Writing an output file so that a reader never sees it half written.
#pragma once

#include <string>
#include <string_view>

namespace labanseg {

// Writes `contents` to a temporary file in the folder of `path`, then renames it over `path`
// (std::filesystem::rename, atomic on POSIX file systems). The folder must exist. On failure
// the temporary file is removed, `path` is left as it was, and InputError "PATH: message" is
// thrown (folder missing, not writable, disk full).
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace labanseg
