// The one error type of the authoring library's readers: bad input a user can fix.
//
// what() is a single line "PATH:LINE: message" (text formats) or "PATH: byte N: message"
// (binary formats), so the CLI prints it as is and exits non-zero.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace labanseg {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;

  // "path:line: message"; line is 1-based, 0 omits it.
  static InputError at_line(const std::string& path, std::int64_t line, const std::string& message);
  // "path: byte N: message"; offset is 0-based.
  static InputError at_byte(const std::string& path, std::uint64_t offset, const std::string& message);
  // "path: message".
  static InputError in_file(const std::string& path, const std::string& message);
};

}  // namespace labanseg
