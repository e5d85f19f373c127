// Private to the document: names as the animator types them, without surrounding blanks.
#pragma once

#include <string>

namespace labanseg {

// `s` without leading and trailing spaces, tabs and line ends ("" when nothing else is left).
inline std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

}  // namespace labanseg
