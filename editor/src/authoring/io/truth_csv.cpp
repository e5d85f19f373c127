#include "labanseg/authoring/io/truth_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

constexpr std::size_t kMaxFileBytes = std::size_t(64) << 20;
constexpr std::size_t kMaxRows = 1000000;
constexpr long long kMaxFrame = 1000000000;  // 1-based; ~96 days at 120 fps
constexpr double kMaxSeconds = 1e7;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(trim(line.substr(
        begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) return fields;
    begin = comma + 1;
  }
}

// Column indices found in the header; -1 when absent.
struct Columns {
  int start_frame = -1, end_frame = -1, start_s = -1, end_s = -1;
  int label = -1, annotator = -1, arm = -1;
  int end_window_lo = -1, end_window_hi = -1;

  bool frames() const { return start_frame >= 0 && end_frame >= 0; }
  // Highest column index a row must have.
  int last_needed() const {
    return frames() ? std::max(start_frame, end_frame) : std::max(start_s, end_s);
  }
};

Columns parse_header(std::string_view line, const std::string& path, std::int64_t line_number) {
  Columns c;
  const std::vector<std::string_view> fields = split_fields(line);
  struct Named {
    const char* name;
    int Columns::*slot;
  };
  const Named known[] = {{"start_frame", &Columns::start_frame},
                         {"end_frame", &Columns::end_frame},
                         {"start_s", &Columns::start_s},
                         {"end_s", &Columns::end_s},
                         {"label", &Columns::label},
                         {"annotator", &Columns::annotator},
                         {"arm", &Columns::arm},
                         {"end_window_lo", &Columns::end_window_lo},
                         {"end_window_hi", &Columns::end_window_hi}};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string name = lower(fields[i]);
    for (const Named& k : known) {
      if (name != k.name) continue;
      if (c.*k.slot >= 0) {
        throw InputError::at_line(path, line_number, "column '" + name + "' appears twice");
      }
      c.*k.slot = static_cast<int>(i);
    }
  }
  if (c.frames()) return c;
  const bool seconds = c.start_s >= 0 && c.end_s >= 0;
  if (seconds) return c;
  std::string missing;
  if (c.start_frame >= 0)
    missing = "missing column end_frame (start_frame is there)";
  else if (c.end_frame >= 0)
    missing = "missing column start_frame (end_frame is there)";
  else if (c.start_s >= 0)
    missing = "missing column end_s (start_s is there)";
  else if (c.end_s >= 0)
    missing = "missing column start_s (end_s is there)";
  else
    missing = "missing columns: the header must name start_frame,end_frame or start_s,end_s";
  throw InputError::at_line(path, line_number,
                            missing + "; found '" + std::string(trim(line)) + "'");
}

long long parse_frame(std::string_view field, const char* column, const std::string& path,
                      std::int64_t line) {
  long long value = 0;
  const char* end = field.data() + field.size();
  const auto result = std::from_chars(field.data(), end, value);
  if (field.empty() || result.ec != std::errc() || result.ptr != end) {
    throw InputError::at_line(path, line,
                              std::string(column) + " '" + std::string(field) +
                                  "' is not a whole number (1-based native frame)");
  }
  if (value < 1) {
    throw InputError::at_line(path, line,
                              std::string(column) + " " + std::to_string(value) +
                                  (value < 0 ? " is negative" : " is 0") + " (frames are 1-based)");
  }
  if (value > kMaxFrame) {
    throw InputError::at_line(
        path, line,
        std::string(column) + " " + std::to_string(value) + " is too large (at most 1e9)");
  }
  return value;
}

double parse_seconds(std::string_view field, const char* column, const std::string& path,
                     std::int64_t line) {
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto result = std::from_chars(field.data(), end, value);
  if (field.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    throw InputError::at_line(
        path, line,
        std::string(column) + " '" + std::string(field) + "' is not a number of seconds");
  }
  if (value < 0.0) {
    throw InputError::at_line(path, line,
                              std::string(column) + " " + std::string(field) + " is negative");
  }
  if (value > kMaxSeconds) {
    throw InputError::at_line(
        path, line,
        std::string(column) + " " + std::string(field) + " is too large (at most 1e7 s)");
  }
  return value;
}

std::string field_or_empty(const std::vector<std::string_view>& fields, int column) {
  if (column < 0 || static_cast<std::size_t>(column) >= fields.size()) return {};
  return std::string(fields[static_cast<std::size_t>(column)]);
}

void check_text_field(const std::string& value, const char* what, const std::string& path) {
  if (value.find_first_of(",\"\r\n") != std::string::npos) {
    throw InputError::in_file(
        path, std::string(what) + " '" + value + "' contains a comma, quote or line break");
  }
}

}  // namespace

std::vector<TruthSpan> parse_truth_csv(std::string_view text, const std::string& path,
                                       double native_fps) {
  if (!(native_fps > 0.0) || !std::isfinite(native_fps)) {
    throw InputError::in_file(path, "reading spans needs the take's frame rate (got " +
                                        std::to_string(native_fps) + " fps)");
  }
  // A UTF-8 byte order mark before the header is not part of the first column's name.
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);

  std::vector<TruthSpan> spans;
  Columns columns;
  bool have_header = false;
  std::int64_t line_number = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t newline = text.find('\n', begin);
    if (newline == std::string_view::npos) newline = text.size();
    const std::string_view line = trim(text.substr(begin, newline - begin));
    begin = newline + 1;
    ++line_number;
    if (line.empty()) continue;
    if (!have_header) {
      columns = parse_header(line, path, line_number);
      have_header = true;
      continue;
    }
    if (spans.size() >= kMaxRows) {
      throw InputError::at_line(path, line_number, "more than 1,000,000 spans");
    }
    const std::vector<std::string_view> fields = split_fields(line);
    const int needed = columns.last_needed() + 1;
    if (static_cast<int>(fields.size()) < needed) {
      throw InputError::at_line(path, line_number,
                                "expected at least " + std::to_string(needed) + " fields, found " +
                                    std::to_string(fields.size()));
    }
    TruthSpan span;
    if (columns.frames()) {
      const long long first = parse_frame(fields[static_cast<std::size_t>(columns.start_frame)],
                                          "start_frame", path, line_number);
      const long long last = parse_frame(fields[static_cast<std::size_t>(columns.end_frame)],
                                         "end_frame", path, line_number);
      if (last < first) {
        throw InputError::at_line(path, line_number,
                                  "end_frame " + std::to_string(last) + " is before start_frame " +
                                      std::to_string(first));
      }
      span.start_frame = static_cast<int>(first - 1);
      span.end_frame = static_cast<int>(last - 1);
      span.start_s = span.start_frame / native_fps;
      span.end_s = span.end_frame / native_fps;
    } else {
      span.start_s = parse_seconds(fields[static_cast<std::size_t>(columns.start_s)], "start_s",
                                   path, line_number);
      span.end_s = parse_seconds(fields[static_cast<std::size_t>(columns.end_s)], "end_s", path,
                                 line_number);
      if (span.end_s < span.start_s) {
        throw InputError::at_line(
            path, line_number,
            "end_s " + std::string(fields[static_cast<std::size_t>(columns.end_s)]) +
                " is before start_s " +
                std::string(fields[static_cast<std::size_t>(columns.start_s)]));
      }
      const double first = std::round(span.start_s * native_fps);
      const double last = std::round(span.end_s * native_fps);
      if (last >= static_cast<double>(kMaxFrame)) {
        throw InputError::at_line(path, line_number, "end_s is beyond 1e9 native frames");
      }
      span.start_frame = static_cast<int>(first);
      span.end_frame = static_cast<int>(last);
    }
    span.label = field_or_empty(fields, columns.label);
    span.annotator = field_or_empty(fields, columns.annotator);
    span.arm = field_or_empty(fields, columns.arm);
    // The annotator's window around the end (native frames, 1-based in the file), when given.
    if (columns.end_window_lo >= 0 && columns.end_window_hi >= 0 &&
        static_cast<std::size_t>(std::max(columns.end_window_lo, columns.end_window_hi)) < fields.size()) {
      const long long lo = parse_frame(fields[static_cast<std::size_t>(columns.end_window_lo)], "end_window_lo", path,
                                       line_number);
      const long long hi = parse_frame(fields[static_cast<std::size_t>(columns.end_window_hi)], "end_window_hi", path,
                                       line_number);
      if (hi < lo) {
        throw InputError::at_line(path, line_number,
                                  "end_window_hi " + std::to_string(hi) + " is before end_window_lo " + std::to_string(lo));
      }
      span.end_window_lo = static_cast<int>(lo - 1);
      span.end_window_hi = static_cast<int>(hi - 1);
    }
    spans.push_back(std::move(span));
  }
  if (!have_header) {
    throw InputError::at_line(path, 1,
                              "empty file; expected a header naming start_frame,end_frame or "
                              "start_s,end_s");
  }
  return spans;
}

std::vector<TruthSpan> read_truth_csv(const std::string& path, double native_fps) {
  return parse_truth_csv(read_file_bytes(path, kMaxFileBytes), path, native_fps);
}

std::string format_truth_csv(const std::vector<TruthSpan>& spans, const std::string& path) {
  std::string out = "start_frame,end_frame,label,arm\n";
  for (const TruthSpan& s : spans) {
    if (s.start_frame < 0 || s.end_frame < s.start_frame) {
      throw InputError::in_file(path, "span [" + std::to_string(s.start_frame) + ", " +
                                          std::to_string(s.end_frame) +
                                          "] (0-based native frames) is not a valid span");
    }
    check_text_field(s.label, "label", path);
    check_text_field(s.arm, "arm", path);
    out += std::to_string(s.start_frame + 1) + "," + std::to_string(s.end_frame + 1) + "," +
           s.label + "," + s.arm + "\n";
  }
  return out;
}

void write_truth_csv(const std::string& path, const std::vector<TruthSpan>& spans) {
  write_file_atomically(path, format_truth_csv(spans, path));
}

}  // namespace labanseg
