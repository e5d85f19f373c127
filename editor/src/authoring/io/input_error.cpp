#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

InputError InputError::at_line(const std::string& path, std::int64_t line,
                               const std::string& message) {
  if (line <= 0) return in_file(path, message);
  return InputError(path + ":" + std::to_string(line) + ": " + message);
}

InputError InputError::at_byte(const std::string& path, std::uint64_t offset,
                               const std::string& message) {
  return InputError(path + ": byte " + std::to_string(offset) + ": " + message);
}

InputError InputError::in_file(const std::string& path, const std::string& message) {
  return InputError(path + ": " + message);
}

}  // namespace labanseg
