// A minimal Intel C3D writer for tests: synthetic takes with known answers, and files whose
// header and parameters state what vendors write when they disagree with the data (a header
// frame range longer than the data, frame counts past the 16-bit header, POINT:USED, SCALE,
// RATE, DATA_START or the analog layout differing from the header). Plus the byte helpers the
// C3D tests use to read and patch such files, and the check of committed fixtures against it.
#pragma once

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

namespace labanseg::test {

// ---------------------------------------------------------------------------------------
// Byte helpers, Intel order.

inline void put_u16(std::string& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<char>(v & 0xFF);
  b[at + 1] = static_cast<char>(v >> 8);
}
inline std::uint16_t get_u16(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[at]) |
                                    (static_cast<std::uint8_t>(b[at + 1]) << 8));
}
inline void put_f32(std::string& b, std::size_t at, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int k = 0; k < 4; ++k)
    b[at + static_cast<std::size_t>(k)] = static_cast<char>((u >> (8 * k)) & 0xFF);
}
inline float get_f32(const std::string& b, std::size_t at) {
  std::uint32_t u = 0;
  for (int k = 0; k < 4; ++k)
    u |= std::uint32_t(static_cast<std::uint8_t>(b[at + static_cast<std::size_t>(k)])) << (8 * k);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
inline void append_u16(std::string& b, std::uint16_t v) {
  b.push_back(static_cast<char>(v & 0xFF));
  b.push_back(static_cast<char>(v >> 8));
}
inline void append_f32(std::string& b, float v) {
  b.append(4, '\0');
  put_f32(b, b.size() - 4, v);
}

// ---------------------------------------------------------------------------------------
// The take to write and what the file states about it.

// How a frame count parameter (POINT:FRAMES, POINT:LONG_FRAMES) is written.
enum class CountStorage { kAbsent, kWord, kFloat };

struct Synthetic {
  std::vector<std::string> labels;
  int frames = 0;  // frames of data written
  float rate = 100.0f;
  float scale = 0.5f;  // < 0: float storage
  std::string units = "mm";
  int analog_per_frame = 0;  // analog samples per frame in the data, all channels
  std::vector<std::pair<std::string, std::string>> extra_point_strings;  // e.g. {"Y_SCREEN", "+Y"}
  // Frame-major positions in file units, and which samples are missing.
  std::vector<Eigen::Vector3d> xyz;
  std::vector<bool> missing;

  // What the header and parameters state where it may differ from the data above; unset
  // means the truth. The default file states the truth and writes neither POINT:FRAMES nor
  // any of the optional parameters.
  struct Stated {
    std::optional<int> header_points, used;                  // header word 2, POINT:USED
    std::optional<int> header_first, header_last;            // header words 4-5 (1, frames)
    std::optional<float> header_scale, point_scale;          // words 7-8, POINT:SCALE
    std::optional<float> header_rate, point_rate;            // words 11-12, POINT:RATE
    int header_block_shift = 0, data_start_shift = 0;        // added to word 9, POINT:DATA_START
    std::optional<int> header_analog;                        // header word 3
    std::optional<std::pair<int, float>> analog_used_rate;   // ANALOG:USED, ANALOG:RATE
    CountStorage frames_storage = CountStorage::kAbsent;     // POINT:FRAMES
    double frames_value = 0;                                 // its value when written
    std::optional<float> long_frames;                        // POINT:LONG_FRAMES (float)
    std::optional<std::pair<std::uint32_t, std::uint32_t>> trial;  // TRIAL first/last frame
    std::vector<std::string> descriptions;                   // POINT:DESCRIPTIONS (+2, 3...)
  } stated;

  Eigen::Vector3d& at(int f, int j) {
    return xyz[static_cast<std::size_t>(f) * labels.size() + static_cast<std::size_t>(j)];
  }
  const Eigen::Vector3d& at(int f, int j) const {
    return xyz[static_cast<std::size_t>(f) * labels.size() + static_cast<std::size_t>(j)];
  }
  void resize() {
    xyz.assign(static_cast<std::size_t>(frames) * labels.size(), Eigen::Vector3d::Zero());
    missing.assign(xyz.size(), false);
  }
  void set_missing(int j, int first, int last) {
    for (int f = first; f <= last; ++f)
      missing[static_cast<std::size_t>(f) * labels.size() + static_cast<std::size_t>(j)] = true;
  }
};

// ---------------------------------------------------------------------------------------
// Parameter records.

inline void append_group(std::string& section, int id, const std::string& name) {
  section.push_back(static_cast<char>(name.size()));
  section.push_back(static_cast<char>(-id));
  section += name;
  append_u16(section, 3);
  section.push_back('\0');  // no description
}

inline void append_record(std::string& section, int group, const std::string& name, int element,
                          const std::vector<int>& dims, const std::string& data) {
  section.push_back(static_cast<char>(name.size()));
  section.push_back(static_cast<char>(group));
  section += name;
  append_u16(section, static_cast<std::uint16_t>(2 + 2 + dims.size() + data.size() + 1));
  section.push_back(static_cast<char>(element));
  section.push_back(static_cast<char>(dims.size()));
  for (int d : dims) section.push_back(static_cast<char>(d));
  section += data;
  section.push_back('\0');  // no description
}

inline void append_word(std::string& section, int group, const std::string& name, unsigned v) {
  std::string data;
  append_u16(data, static_cast<std::uint16_t>(v));
  append_record(section, group, name, 2, {}, data);
}

inline void append_float(std::string& section, int group, const std::string& name, float v) {
  std::string data;
  append_f32(data, v);
  append_record(section, group, name, 4, {}, data);
}

inline void append_strings(std::string& section, const std::string& name,
                           const std::vector<std::string>& values, std::size_t width) {
  std::string data;
  for (const std::string& v : values) data += v + std::string(width - v.size(), ' ');
  append_record(section, 1, name, -1, {static_cast<int>(width), static_cast<int>(values.size())},
                data);
}

// POINT:<name> with at most 255 strings each, continued in <name>2, <name>3, ...
inline void append_continued_strings(std::string& section, const std::string& name,
                                     const std::vector<std::string>& values) {
  std::size_t width = 4;
  for (const std::string& v : values) width = std::max(width, v.size());
  for (std::size_t first = 0, k = 1; first < values.size(); first += 255, ++k) {
    const std::vector<std::string> chunk(
        values.begin() + static_cast<std::ptrdiff_t>(first),
        values.begin() + static_cast<std::ptrdiff_t>(std::min(values.size(), first + 255)));
    append_strings(section, k == 1 ? name : name + std::to_string(k), chunk, width);
  }
}

// A 32-bit frame number as two 16-bit words, low word first (TRIAL group).
inline void append_two_words(std::string& section, int group, const std::string& name,
                             std::uint32_t v) {
  std::string data;
  append_u16(data, static_cast<std::uint16_t>(v & 0xFFFF));
  append_u16(data, static_cast<std::uint16_t>(v >> 16));
  append_record(section, group, name, 2, {2}, data);
}

// The optional parameters of `s.stated` (none by default), between the labels and DATA_START.
inline void append_stated_parameters(std::string& section, const Synthetic& s) {
  const Synthetic::Stated& st = s.stated;
  if (st.frames_storage == CountStorage::kWord) {
    append_word(section, 1, "FRAMES", static_cast<unsigned>(st.frames_value));
  } else if (st.frames_storage == CountStorage::kFloat) {
    append_float(section, 1, "FRAMES", static_cast<float>(st.frames_value));
  }
  if (st.long_frames) append_float(section, 1, "LONG_FRAMES", *st.long_frames);
  if (!st.descriptions.empty()) append_continued_strings(section, "DESCRIPTIONS", st.descriptions);
  if (st.analog_used_rate) {
    append_group(section, 2, "ANALOG");
    append_word(section, 2, "USED", static_cast<unsigned>(st.analog_used_rate->first));
    append_float(section, 2, "RATE", st.analog_used_rate->second);
  }
  if (st.trial) {
    append_group(section, 3, "TRIAL");
    append_two_words(section, 3, "ACTUAL_START_FIELD", st.trial->first);
    append_two_words(section, 3, "ACTUAL_END_FIELD", st.trial->second);
  }
}

// ---------------------------------------------------------------------------------------

inline std::string write_c3d(const Synthetic& s) {
  const Synthetic::Stated& st = s.stated;
  const bool floats = s.scale < 0;
  const std::size_t points = s.labels.size();
  std::string section;
  append_group(section, 1, "POINT");
  append_word(section, 1, "USED", static_cast<unsigned>(st.used.value_or(static_cast<int>(points))));
  append_float(section, 1, "SCALE", st.point_scale.value_or(s.scale));
  append_float(section, 1, "RATE", st.point_rate.value_or(s.rate));
  append_record(section, 1, "UNITS", -1, {static_cast<int>(s.units.size())}, s.units);
  for (const auto& [name, value] : s.extra_point_strings) {
    append_record(section, 1, name, -1, {static_cast<int>(value.size())}, value);
  }
  append_continued_strings(section, "LABELS", s.labels);
  append_stated_parameters(section, s);
  const std::size_t data_start_at = section.size();
  append_record(section, 1, "DATA_START", 2, {}, std::string(2, '\0'));
  section.push_back('\0');  // end of the section
  section.push_back('\0');
  const std::size_t blocks = (section.size() + 4 + 511) / 512;
  const int data_block = static_cast<int>(2 + blocks);
  put_u16(section, data_start_at + 2 + 10 + 2 + 2,
          static_cast<std::uint16_t>(data_block + st.data_start_shift));

  std::string b(512, '\0');
  b[0] = 2;
  b[1] = 0x50;
  put_u16(b, 2, static_cast<std::uint16_t>(st.header_points.value_or(static_cast<int>(points))));
  put_u16(b, 4, static_cast<std::uint16_t>(st.header_analog.value_or(s.analog_per_frame)));
  put_u16(b, 6, static_cast<std::uint16_t>(st.header_first.value_or(1)));
  put_u16(b, 8, static_cast<std::uint16_t>(st.header_last.value_or(s.frames)));
  put_f32(b, 12, st.header_scale.value_or(s.scale));
  put_u16(b, 16, static_cast<std::uint16_t>(data_block + st.header_block_shift));
  put_f32(b, 20, st.header_rate.value_or(s.rate));
  std::string params(4, '\0');
  params[1] = 0x50;
  params[2] = static_cast<char>(blocks);
  params[3] = 84;
  params += section;
  params.resize(blocks * 512, '\0');
  b += params;
  for (int f = 0; f < s.frames; ++f) {
    for (std::size_t j = 0; j < points; ++j) {
      const std::size_t i = static_cast<std::size_t>(f) * points + j;
      const Eigen::Vector3d& p = s.xyz[i];
      if (floats) {
        for (int c = 0; c < 3; ++c) append_f32(b, static_cast<float>(p[c]));
        append_f32(b, s.missing[i] ? -1.0f : 1.0f);
      } else {
        for (int c = 0; c < 3; ++c) {
          append_u16(b, static_cast<std::uint16_t>(
                            static_cast<std::int16_t>(std::lround(p[c] / s.scale))));
        }
        append_u16(b, s.missing[i] ? 0xFFFF : 0x0102);
      }
    }
    for (int a = 0; a < s.analog_per_frame; ++a) {  // junk that must be skipped
      if (floats)
        append_f32(b, 9999.0f);
      else
        append_u16(b, 0x7ABC);
    }
  }
  b.resize((b.size() + 511) / 512 * 512, '\0');
  return b;
}

// Checks that the committed file `relative` (a path in the source tree) holds `bytes`; with
// `write` (LABANSEG_WRITE_FIXTURES=1 in the environment) writes it first.
inline void check_committed_fixture(const std::string& relative, const std::string& bytes,
                                    bool write) {
  const std::string path = source_path(relative);
  if (write) std::ofstream(path, std::ios::binary) << bytes;
  CHECK(read_file_bytes(path) == bytes);
}

}  // namespace labanseg::test
