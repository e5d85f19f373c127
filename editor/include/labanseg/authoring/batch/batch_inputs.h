// The takes of a batch (`labanseg batch INPUT...`): take files, folders searched recursively for
// every format the loaders read, and manifests (one path a line). Each take gets the path its
// outputs take under the output folder, mirroring the input tree.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace labanseg {

struct BatchTake {
  std::string path;      // as opened (the input's spelling joined with the path found under it)
  std::string relative;  // outputs' path under the batch folder, '/'-separated, with extension
  std::uintmax_t bytes = 0;  // file size: the shard rule balances it
};

// Every take of `inputs`, sorted by `relative`, each once. A take is a file whose extension
// load_take() reads (is_take_extension(); an .asf alone is a skeleton, not a take).
//  - a take file: relative = its file name;
//  - a folder: every take file under it (recursively, symbolic links followed, hidden files and
//    folders skipped), relative = the folder's own name / the path under it;
//  - any other file: a manifest, one path a line (relative to the manifest's folder; blank lines
//    and lines starting with '#' skipped), each a take file or a folder as above; relative =
//    the path as written, without "../" parts and a leading '/'.
// The same file reached twice is kept once (a note says so). Throws InputError for an input or
// manifest line that does not exist ("MANIFEST:LINE: ..."), a manifest line that is neither a
// take nor a folder, and two different files that would write the same outputs.
std::vector<BatchTake> collect_batch_takes(const std::vector<std::string>& inputs,
                                           std::vector<std::string>* notes = nullptr);

}  // namespace labanseg
