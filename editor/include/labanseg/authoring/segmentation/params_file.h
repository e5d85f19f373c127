// Tuned parameters of a method, as `labanseg tune` writes them and `labanseg eval --params` /
// `labanseg segment --params` read them:
//
//   {"method": "velocity", "params": {"boundary_speed": 1.5, ...},
//    "tuned_on": ["86_01.amc"], "score": 12.5}
//
// `tuned_on` and `score` are informative (the takes the descent ran on and its final summed
// similarity score); a reader needs only `method` and `params`.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

struct ParamsFile {
  std::string method;
  MethodParams params;
  std::vector<std::string> tuned_on;
  double score = 0.0;
};

std::string params_to_json(const ParamsFile& file);
// Writes atomically. Throws InputError naming `path` when it cannot be written.
void write_params_file(const std::string& path, const ParamsFile& file);
// Parses `text` (`path` names it in errors). Throws InputError "PATH: message" for text that
// is not JSON (with the byte offset), a missing or mistyped "method" or "params", or a
// parameter that is not a finite number. Does not check the names against the method: use
// resolve_params for that.
ParamsFile parse_params_file(const std::string& text, const std::string& path);
// Reads (at most 16 MiB) and parses a file.
ParamsFile read_params_file(const std::string& path);

}  // namespace labanseg
