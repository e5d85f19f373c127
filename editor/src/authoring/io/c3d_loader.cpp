// C3D reader (https://www.c3d.org): the 512-byte header, the parameter section (groups and
// parameters), and the 3D point data (integer or float storage, analog samples skipped).
//
// Byte order and float format come from the processor type, byte 4 of the parameter section:
// 84 Intel (little-endian IEEE), 85 DEC (little-endian 16-bit words, DEC F-floats), 86 MIPS
// (big-endian IEEE). It is read before anything else so that the header's own floats (scale,
// frame rate) are decoded correctly.
//
// What the data section holds. The header copies several parameters, vendors fill the copies
// and the parameters inconsistently, and reference readers settle it differently: ezc3d
// (pyomeca/ezc3d, src/ezc3d.cpp updateHeader) takes POINT:USED, POINT:RATE and a non-zero
// POINT:FRAMES over the header; py-c3d (EmbodiedCognition/py-c3d, c3d/c3d.py) takes the
// parameters, and as the last frame the first of TRIAL:ACTUAL_END_FIELD, POINT:LONG_FRAMES
// and POINT:FRAMES that is not below header word 5; BTK (Biomechanical-ToolKit/BTKCore, btkC3DFileIO.cpp)
// keeps the header's marker count and scale; all three take the data start from header word 9
// while the C3D user guide (c3d.org, "POINT:DATA_START") says the parameter must be used.
// This reader lets the bytes present decide:
//   1. Each quantity of the data layout gets the distinct values the file states, in this
//      order of preference:
//        frames   POINT:FRAMES unless it is 65535; TRIAL:ACTUAL_END_FIELD - ACTUAL_START_FIELD
//                 + 1 (each two unsigned 16-bit words, low word first); POINT:LONG_FRAMES;
//                 POINT:FRAMES = 65535; header words 4-5 (last - first + 1). This is the user
//                 guide's "Reading the frame count": POINT:FRAMES is the count unless it is
//                 65535, the 16-bit limit, when the TRIAL fields or LONG_FRAMES hold it; the
//                 header's words are the raw frame range and overflow past 65535 frames.
//                 POINT:FRAMES and LONG_FRAMES are read by their own type: a 16-bit word as
//                 unsigned (the guide: a negative signed value means unsigned), a float
//                 truncated (as ezc3d and py-c3d do), a byte.
//        markers  POINT:USED, header word 2.
//        scale    POINT:SCALE, header words 7-8 (negative: float storage, "POINT:SCALE").
//        start    POINT:DATA_START, header word 9.
//        analog   ANALOG:USED x (ANALOG:RATE / frame rate) samples per frame, as ezc3d and
//                 py-c3d compute them; header word 3.
//   2. Of every combination of these values the reader takes one under which the data
//      section ends in the file's last 512-byte block (the claimed frames are all there and
//      at most padding follows); else one under which at least one whole frame is present;
//      ties go to the preferred values. A file that agrees with itself therefore reads as
//      every reference reader reads it, and a disagreement is settled by the data -- unless
//      both readings end in the last block (a take so short that they differ by less than
//      512 bytes), when the preferred one is taken.
//   3. The frames read are the claimed count, or the whole frames present when fewer (as
//      ezc3d and py-c3d stop at the end of the file); with no usable count, every whole frame.
//   4. Frame rate: POINT:RATE, else header words 11-12, whichever is usable first.
//   5. Labels: POINT:LABELS continued in LABELS2, LABELS3, ... (the guide, "Additional POINT
//      parameters"); markers without one are named *N. POINT:DESCRIPTIONS (and
//      DESCRIPTIONS2, ...) are only checked against the marker count.
// Every disagreement, and a data section shorter than claimed, is a note in Take::notes. Only
// a file with no whole frame under any combination (or a parameter section that cannot be
// walked) is refused.
//
// Up axis, in this order:
//   1. POINT:Y_SCREEN ("+Z", "-Y", ...) when present: the axis the capture software shows
//      upwards on screen.
//   2. Else the lab axis along which the head markers (LFHD/RFHD/LBHD/RBHD; else the sternum)
//      sit above the ankle markers (LANK/RANK; else the pelvis markers), averaged over every
//      frame where all of them are present, when one axis carries most of that offset.
//   3. Else +Z, the usual lab convention.
// The lab frame is then turned by a proper rotation that takes that axis to +Y, so the take
// stays right-handed (for +Z up: x' = x, y' = z, z' = -y).
#include "labanseg/authoring/io/c3d_loader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/runtime/joint_roles.h"

namespace labanseg {
namespace {

constexpr std::size_t kBlockBytes = 512;
constexpr std::uint8_t kKeyByte = 0x50;
constexpr int kMaxPoints = 10000;
constexpr std::int64_t kMaxFrames = 10'000'000;
// Marker samples (frames x markers) a take may hold: 50 M samples are ~3 GB in memory.
constexpr std::uint64_t kMaxSamples = 50'000'000;

enum class Processor : std::uint8_t { kIntel = 84, kDec = 85, kMips = 86 };

const char* processor_name(Processor p) {
  switch (p) {
    case Processor::kIntel:
      return "Intel";
    case Processor::kDec:
      return "DEC";
    case Processor::kMips:
      return "MIPS";
  }
  return "unknown";
}

std::string hex_byte(unsigned value) {
  static const char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  s += kDigits[(value >> 4) & 0xF];
  s += kDigits[value & 0xF];
  return s;
}

// Reads numbers from the file in its processor's byte order and float format. Every read
// is bounds-checked by its caller (see `require`).
class ByteReader {
 public:
  ByteReader(std::string_view bytes, Processor processor) : bytes_(bytes), processor_(processor) {}

  std::uint8_t u8(std::size_t at) const { return static_cast<std::uint8_t>(bytes_[at]); }
  std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(u8(at)); }
  std::uint16_t u16(std::size_t at) const {
    const unsigned a = u8(at), b = u8(at + 1);
    return static_cast<std::uint16_t>(processor_ == Processor::kMips ? (a << 8) | b : (b << 8) | a);
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  double f32(std::size_t at) const {
    if (processor_ == Processor::kDec) return dec_float(at);
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t byte = u8(at + static_cast<std::size_t>(k));
      bits |= processor_ == Processor::kMips ? byte << (8 * (3 - k)) : byte << (8 * k);
    }
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

 private:
  // DEC F-float: two little-endian 16-bit words, the first holding sign (bit 15), an 8-bit
  // exponent with bias 128 (bits 14-7) and the top 7 fraction bits; the second the low 16
  // fraction bits. Value = (0.5 + fraction / 2^24) * 2^(exponent - 128), i.e. the IEEE
  // float with the two words swapped, divided by 4. Exponent 0 is zero.
  double dec_float(std::size_t at) const {
    const std::uint32_t high = u16(at), low = u16(at + 2);
    const int exponent = static_cast<int>((high >> 7) & 0xFF);
    if (exponent == 0) return 0.0;
    const std::uint32_t fraction = ((high & 0x7F) << 16) | low;
    const double mantissa = 0.5 + static_cast<double>(fraction) / 16777216.0;
    const double value = std::ldexp(mantissa, exponent - 128);
    return (high & 0x8000) ? -value : value;
  }

  std::string_view bytes_;
  Processor processor_;
};

struct Parameter {
  int group_id = 0;
  std::string name;  // upper case
  int type = 0;      // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::size_t record_at = 0;  // byte offset of the record
  std::size_t data_at = 0;    // byte offset of its data
  std::size_t element_count = 0;
};

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\0' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\0' || s[b - 1] == '\t')) --b;
  return std::string(s.substr(a, b - a));
}

// The parsed file: header fields, parameters, and a reader for numbers.
class C3dFile {
 public:
  C3dFile(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {
    read_header();
    read_parameters();
  }

  const std::string& path() const { return path_; }
  std::size_t size() const { return bytes_.size(); }
  const ByteReader& reader() const { return reader_; }
  Processor processor() const { return processor_; }
  std::size_t parameter_start() const { return parameter_start_; }

  // Header words (1-based word numbers as in the C3D documentation).
  std::uint16_t header_word(int word) const {
    return reader_.u16(static_cast<std::size_t>(2 * (word - 1)));
  }
  double header_float(int word) const {
    return reader_.f32(static_cast<std::size_t>(2 * (word - 1)));
  }

  const Parameter* find(std::string_view group, std::string_view name) const {
    const auto g = group_ids_.find(std::string(group));
    if (g == group_ids_.end()) return nullptr;
    for (const Parameter& p : parameters_) {
      if (p.group_id == g->second && p.name == name) return &p;
    }
    return nullptr;
  }

  // Element `index` of a numeric parameter as a double (int16 read as signed unless
  // `unsigned_int`); nullopt when absent, of char type or too short.
  std::optional<double> number(const Parameter* p, std::size_t index = 0,
                               bool unsigned_int = false) const {
    if (p == nullptr || p->type == -1 || index >= p->element_count) return std::nullopt;
    const std::size_t at = p->data_at + index * static_cast<std::size_t>(p->type);
    if (p->type == 1) return reader_.u8(at);
    if (p->type == 2) return unsigned_int ? double(reader_.u16(at)) : double(reader_.i16(at));
    return reader_.f32(at);
  }

  // The strings of a char parameter: dims [length, count...] (one string when 1-D).
  std::vector<std::string> strings(const Parameter* p) const {
    std::vector<std::string> out;
    if (p == nullptr || p->type != -1) return out;
    if (p->dims.empty()) {
      if (p->element_count > 0) out.push_back(trim(bytes_.substr(p->data_at, 1)));
      return out;
    }
    const std::size_t length = static_cast<std::size_t>(p->dims[0]);
    if (length == 0) return out;
    const std::size_t count = p->element_count / length;
    for (std::size_t k = 0; k < count; ++k) {
      out.push_back(trim(bytes_.substr(p->data_at + k * length, length)));
    }
    return out;
  }

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw InputError::at_byte(path_, at, what);
  }

 private:
  void read_header() {
    const std::size_t n = bytes_.size();
    if (n < kBlockBytes) {
      fail(n, "the file is " + std::to_string(n) +
                  " bytes long, shorter than the 512-byte C3D header");
    }
    const auto byte = [&](std::size_t at) { return static_cast<std::uint8_t>(bytes_[at]); };
    if (byte(1) != kKeyByte) {
      fail(1, "expected the C3D key byte 0x50, found " + hex_byte(byte(1)) + " (not a C3D file?)");
    }
    const std::size_t block = byte(0);
    if (block < 2)
      fail(0, "the parameter section pointer is block " + std::to_string(block) +
                  " (expected 2 or more)");
    parameter_start_ = (block - 1) * kBlockBytes;
    if (parameter_start_ + 4 > n) {
      fail(0, "the parameter section pointer (block " + std::to_string(block) + ", byte " +
                  std::to_string(parameter_start_) + ") is past the end of the file (" +
                  std::to_string(n) + " bytes)");
    }
    const std::uint8_t processor = byte(parameter_start_ + 3);
    if (processor < 84 || processor > 86) {
      fail(parameter_start_ + 3, "unknown processor type " + std::to_string(processor) +
                                     " (expected 84 Intel, 85 DEC or 86 MIPS)");
    }
    processor_ = static_cast<Processor>(processor);
    reader_ = ByteReader(bytes_, processor_);
  }

  void read_parameters() {
    const std::size_t blocks = reader_.u8(parameter_start_ + 2);
    // A block count of 0 or one running past the file: read up to the end of the file and
    // let the records' own offsets end the section.
    std::size_t end = parameter_start_ + std::max<std::size_t>(blocks, 1) * kBlockBytes;
    if (blocks == 0 || end > bytes_.size()) end = bytes_.size();
    const std::string end_name =
        std::string(end == bytes_.size() ? "the file" : "the parameter section") + " (byte " +
        std::to_string(end) + ")";
    std::size_t at = parameter_start_ + 4;
    std::map<int, std::string> group_names;
    const auto require = [&](std::size_t from, std::size_t count, const std::string& what) {
      if (from + count > end) fail(from, what + " runs past the end of " + end_name);
    };
    while (at + 2 <= end) {
      const int name_length = reader_.i8(at);
      const int group_id = reader_.i8(at + 1);
      if (name_length == 0) break;  // end of the section
      const std::size_t length = static_cast<std::size_t>(std::abs(name_length));  // < 0: locked
      require(at, 4 + length, "parameter record");
      std::string name = upper(std::string(bytes_.substr(at + 2, length)));
      const std::size_t offset_at = at + 2 + length;
      const int next_offset = reader_.i16(offset_at);
      if (group_id < 0) {
        group_names.emplace(-group_id, name);
      } else if (group_id > 0) {
        Parameter p;
        p.group_id = group_id;
        p.name = name;
        p.record_at = at;
        const std::size_t type_at = offset_at + 2;
        require(type_at, 2, "parameter '" + name + "'");
        p.type = reader_.i8(type_at);
        if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) {
          fail(type_at, "parameter '" + name + "' has element size " + std::to_string(p.type) +
                            " (expected -1 char, 1 byte, 2 int16 or 4 float)");
        }
        const std::size_t dim_count = reader_.u8(type_at + 1);
        if (dim_count > 7) {
          fail(type_at + 1, "parameter '" + name + "' has " + std::to_string(dim_count) +
                                " dimensions (at most 7)");
        }
        require(type_at + 2, dim_count, "parameter '" + name + "' dimensions");
        std::uint64_t count = 1;
        for (std::size_t d = 0; d < dim_count; ++d) {
          p.dims.push_back(reader_.u8(type_at + 2 + d));
          count *= static_cast<std::uint64_t>(p.dims.back());
        }
        p.data_at = type_at + 2 + dim_count;
        const std::uint64_t data_bytes = count * static_cast<std::uint64_t>(std::abs(p.type));
        if (data_bytes > end - std::min(end, p.data_at)) {
          fail(p.data_at, "parameter '" + name + "' data (" + std::to_string(data_bytes) +
                              " bytes) runs past the end of " + end_name);
        }
        p.element_count = static_cast<std::size_t>(count);
        parameters_.push_back(std::move(p));
      }
      if (next_offset == 0) break;  // last record
      if (next_offset < 2) {
        fail(offset_at, "parameter record '" + name + "' points to the next record at offset " +
                            std::to_string(next_offset) + " (must point forwards)");
      }
      at = offset_at + static_cast<std::size_t>(next_offset);
    }
    for (const auto& [id, group] : group_names) group_ids_.emplace(group, id);
  }

  std::string_view bytes_;
  std::string path_;
  std::size_t parameter_start_ = 0;
  Processor processor_ = Processor::kIntel;
  ByteReader reader_{std::string_view(), Processor::kIntel};
  std::vector<Parameter> parameters_;
  std::map<std::string, int> group_ids_;
};

// Byte offset to name in an error about a parameter (its record) or the header.
std::size_t where(const Parameter* p, std::size_t header_at) {
  return p != nullptr ? p->record_at : header_at;
}

// ---------------------------------------------------------------------------------------
// Header and parameters: what the data section holds (the rules at the top of this file).

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7g", value);
  return text;
}

// The distinct values a file states for one quantity (the frame count, the marker count, ...),
// in this reader's order of preference, each with the places that state it.
class Claims {
 public:
  explicit Claims(std::string quantity) : quantity_(std::move(quantity)) {}

  // Adds `value` as stated by `source` (byte `at` is named in errors about it); nothing when
  // absent or not finite. A value already stated only gains the source.
  void add(std::optional<double> value, const std::string& source, std::size_t at) {
    if (!value || !std::isfinite(*value)) return;
    for (Claim& claim : claims_) {
      if (claim.value == *value) {
        claim.sources.push_back(source);
        return;
      }
    }
    claims_.push_back({*value, {source}, at});
  }

  std::size_t size() const { return claims_.size(); }
  double value(std::size_t k) const { return claims_[k].value; }
  std::size_t at(std::size_t k) const { return claims_[k].at; }
  // "POINT:USED" or "POINT:FRAMES and header words 4-5 (frames 1-29)".
  std::string sources(std::size_t k) const {
    std::string out;
    for (const std::string& s : claims_[k].sources) out += (out.empty() ? "" : " and ") + s;
    return out;
  }

  // The note for a quantity stated differently, e.g. "markers: POINT:USED says 6, header
  // word 2 says 5; using 5 from header word 2, which the data section fits".
  std::string disagreement(std::size_t chosen, bool data_fits) const {
    std::string out = quantity_ + ": ";
    for (std::size_t k = 0; k < claims_.size(); ++k) {
      out += (k ? ", " : "") + sources(k) + (claims_[k].sources.size() > 1 ? " say " : " says ") +
             format_value(claims_[k].value);
    }
    out += "; using " + format_value(value(chosen)) + " from " + sources(chosen);
    if (data_fits) out += ", which the data section fits";
    return out;
  }

 private:
  struct Claim {
    double value;
    std::vector<std::string> sources;
    std::size_t at;
  };
  std::string quantity_;
  std::vector<Claim> claims_;
};

// A frame count parameter (POINT:FRAMES, POINT:LONG_FRAMES) read by its own type: a 16-bit
// word as unsigned, a float truncated, a byte; nullopt when absent or of char type.
std::optional<double> frame_count_parameter(const C3dFile& file, const Parameter* p) {
  const std::optional<double> value = file.number(p, 0, true);
  if (!value) return std::nullopt;
  return std::trunc(*value);
}

// A 32-bit frame number stored as two unsigned 16-bit words, low word first (the TRIAL
// fields); nullopt unless the parameter holds two 16-bit words.
std::optional<double> two_word_frame(const C3dFile& file, const Parameter* p) {
  if (p == nullptr || p->type != 2 || p->element_count < 2) return std::nullopt;
  return *file.number(p, 0, true) + 65536.0 * *file.number(p, 1, true);
}

// The frame counts the file states, in the order of the C3D user guide's "Reading the frame
// count" (see the top of this file).
Claims frame_claims(const C3dFile& file) {
  Claims claims("frames");
  const Parameter* frames_p = file.find("POINT", "FRAMES");
  const std::optional<double> frames = frame_count_parameter(file, frames_p);
  const bool at_16_bit_limit = frames && *frames == 65535.0;
  if (!at_16_bit_limit) claims.add(frames, "POINT:FRAMES", where(frames_p, 0));
  const Parameter* start_p = file.find("TRIAL", "ACTUAL_START_FIELD");
  const Parameter* end_p = file.find("TRIAL", "ACTUAL_END_FIELD");
  const std::optional<double> start = two_word_frame(file, start_p);
  const std::optional<double> end = two_word_frame(file, end_p);
  if (start && end) {
    claims.add(*end - *start + 1.0,
               "TRIAL:ACTUAL_START_FIELD/END_FIELD (frames " + format_value(*start) + "-" +
                   format_value(*end) + ")",
               start_p->record_at);
  }
  const Parameter* long_p = file.find("POINT", "LONG_FRAMES");
  claims.add(frame_count_parameter(file, long_p), "POINT:LONG_FRAMES", where(long_p, 0));
  if (at_16_bit_limit) claims.add(frames, "POINT:FRAMES", where(frames_p, 0));
  const double first = file.header_word(4), last = file.header_word(5);
  claims.add(last - first + 1.0,
             "header words 4-5 (frames " + format_value(first) + "-" + format_value(last) + ")",
             6);
  return claims;
}

// The number of the first frame, for the take's notes: TRIAL:ACTUAL_START_FIELD, else header
// word 4.
std::int64_t first_frame_number(const C3dFile& file) {
  const std::optional<double> start = two_word_frame(file, file.find("TRIAL", "ACTUAL_START_FIELD"));
  return static_cast<std::int64_t>(start.value_or(file.header_word(4)));
}

// A quantity stated by one parameter and its copy in the header.
Claims parameter_and_header(const C3dFile& file, const std::string& quantity,
                            const char* group, const char* name, std::optional<double> header,
                            const std::string& header_words, std::size_t header_at,
                            bool unsigned_int = true) {
  Claims claims(quantity);
  const Parameter* p = file.find(group, name);
  claims.add(file.number(p, 0, unsigned_int), std::string(group) + ":" + name, where(p, header_at));
  claims.add(header, header_words, header_at);
  return claims;
}

// Analog samples per frame, all channels together: ANALOG:USED channels times ANALOG:RATE /
// `fps` samples each (header word 10 when ANALOG:RATE is absent), then header word 3.
Claims analog_claims(const C3dFile& file, double fps) {
  Claims claims("analog samples per frame");
  const Parameter* used_p = file.find("ANALOG", "USED");
  if (const std::optional<double> channels = file.number(used_p, 0, true)) {
    const std::optional<double> rate = file.number(file.find("ANALOG", "RATE"));
    const double per_channel = rate ? std::round(*rate / fps) : double(file.header_word(10));
    if (per_channel >= 0.0 && per_channel <= 65535.0) {
      claims.add(*channels * per_channel, "ANALOG:USED x ANALOG:RATE / frame rate",
                 used_p->record_at);
    }
  }
  claims.add(file.header_word(3), "header word 3", 4);
  return claims;
}

// Frames per second: the first usable of POINT:RATE and header words 11-12; a note when they
// differ. Throws when neither is usable.
double decide_rate(const C3dFile& file, std::vector<std::string>& notes) {
  const Parameter* rate_p = file.find("POINT", "RATE");
  const Claims rates =
      parameter_and_header(file, "frame rate", "POINT", "RATE", file.header_float(11),
                           "header words 11-12", 20);
  for (std::size_t k = 0; k < rates.size(); ++k) {
    const double fps = rates.value(k);
    if (!(fps > 0.0 && fps <= 10000.0)) continue;
    if (rates.size() > 1) notes.push_back(rates.disagreement(k, false));
    return fps;
  }
  const double fps = file.number(rate_p).value_or(file.header_float(11));
  file.fail(where(rate_p, 20), "the frame rate is " + std::to_string(fps) +
                                   " (expected more than 0 and at most 10000 fps)");
}

// Counts and offsets arrive as doubles from the file; as whole numbers clamped to [0, 2^50]
// they convert without overflow.
std::uint64_t whole(double value) {
  return value > 0.0 ? static_cast<std::uint64_t>(std::min(std::floor(value), 0x1p50)) : 0;
}

// One reading of the data section: where it starts, what one frame holds, how many frames.
struct DataLayout {
  std::uint64_t data_block = 0;     // 512-byte block of the first frame, 1-based as in the file
  std::uint64_t points = 0;         // markers per frame
  double scale = 0.0;               // < 0: float storage; |scale|: file units per int16 step
  std::uint64_t analog_values = 0;  // analog samples per frame, all channels together
  std::uint64_t frames = 0;         // frames claimed; 0 when no usable count is stated

  bool float_storage() const { return scale < 0.0; }
  std::uint64_t data_at() const { return data_block >= 1 ? (data_block - 1) * kBlockBytes : 0; }
  std::uint64_t frame_bytes() const {
    return (4 * points + analog_values) * (float_storage() ? 4 : 2);
  }
  // Whole frames the file holds from data_at(); 0 when the layout cannot be read at all.
  std::uint64_t frames_present(std::uint64_t file_size) const {
    const bool usable = data_block >= 2 && points >= 1 && scale != 0.0 && frame_bytes() > 0;
    if (!usable || data_at() > file_size) return 0;
    return (file_size - data_at()) / frame_bytes();
  }
  // 2: the claimed frames are all present and at most one block of padding follows them;
  // 1: at least one whole frame is present; 0: none.
  int agreement(std::uint64_t file_size) const {
    const std::uint64_t present = frames_present(file_size);
    if (present == 0) return 0;
    if (frames == 0 || present < frames) return 1;
    return file_size - (data_at() + frames * frame_bytes()) < kBlockBytes ? 2 : 1;
  }
};

// The layout quantities, in the order they are listed in LayoutClaims.
enum LayoutQuantity { kFrames, kPoints, kScale, kDataStart, kAnalog, kLayoutQuantities };
using LayoutClaims = std::array<const Claims*, kLayoutQuantities>;
using LayoutPick = std::array<std::size_t, kLayoutQuantities>;  // index into each Claims

DataLayout layout_of(const LayoutClaims& claims, const LayoutPick& pick) {
  DataLayout layout;
  layout.frames = whole(claims[kFrames]->value(pick[kFrames]));
  layout.points = whole(claims[kPoints]->value(pick[kPoints]));
  layout.scale = claims[kScale]->value(pick[kScale]);
  layout.data_block = whole(claims[kDataStart]->value(pick[kDataStart]));
  layout.analog_values = whole(claims[kAnalog]->value(pick[kAnalog]));
  return layout;
}

// The pick with the best agreement with `file_size`, ties to the lowest sum of indices (the
// most preferred values), then to the first enumerated. Every Claims holds at least one value.
LayoutPick choose_layout(const LayoutClaims& claims, std::uint64_t file_size) {
  LayoutPick pick{}, best{};
  int best_agreement = -1;
  std::size_t best_rank = 0;
  while (true) {
    const int agreement = layout_of(claims, pick).agreement(file_size);
    std::size_t rank = 0;
    for (std::size_t k : pick) rank += k;
    if (agreement > best_agreement || (agreement == best_agreement && rank < best_rank)) {
      best = pick, best_agreement = agreement, best_rank = rank;
    }
    // Next pick: count up in a mixed radix whose digits are the claim counts.
    std::size_t q = 0;
    while (q < pick.size() && ++pick[q] == claims[q]->size()) pick[q++] = 0;
    if (q == pick.size()) return best;
  }
}

// Throws for a chosen layout this reader cannot read: no markers or more than it accepts, a
// zero scale, a data start inside the header, not one whole frame, or too many samples.
void refuse_unreadable(const C3dFile& file, const DataLayout& layout, const LayoutClaims& claims,
                       const LayoutPick& pick) {
  const auto at = [&](LayoutQuantity q) { return claims[q]->at(pick[q]); };
  if (layout.points > static_cast<std::uint64_t>(kMaxPoints)) {
    file.fail(at(kPoints), "the file claims " + std::to_string(layout.points) +
                               " markers, more than the " + std::to_string(kMaxPoints) +
                               " this reader accepts");
  }
  if (layout.points == 0) {
    file.fail(at(kPoints),
              "the file has no 3D markers (" + claims[kPoints]->sources(pick[kPoints]) + ": 0)");
  }
  if (layout.scale == 0.0) {
    file.fail(at(kScale), "the point scale factor is 0 (expected a non-zero number)");
  }
  if (layout.data_block < 2) {
    file.fail(at(kDataStart), "the data section starts at block " +
                                  std::to_string(layout.data_block) + " (expected 2 or more)");
  }
  const std::uint64_t present = layout.frames_present(file.size());
  if (present == 0) {
    const std::uint64_t claimed = std::max<std::uint64_t>(layout.frames, 1);
    const std::uint64_t available =
        layout.data_at() <= file.size() ? file.size() - layout.data_at() : 0;
    char expected[32];  // claimed frames x frame bytes may pass 2^64: printed from a long double
    std::snprintf(expected, sizeof expected, "%.0Lf",
                  static_cast<long double>(claimed) * layout.frame_bytes());
    file.fail(layout.data_at(),
              "the data section should hold " + std::string(expected) + " bytes (" + std::to_string(claimed) + " frames x " +
                  std::to_string(layout.points) + " markers" +
                  (layout.analog_values
                       ? " + " + std::to_string(layout.analog_values) + " analog samples"
                       : "") +
                  ", " + (layout.float_storage() ? "float" : "int16") + ") but " +
                  std::to_string(available) + " bytes are present");
  }
  const std::uint64_t frames = layout.frames ? std::min(layout.frames, present) : present;
  if (frames > static_cast<std::uint64_t>(kMaxFrames)) {
    file.fail(at(kFrames), "the file holds " + std::to_string(frames) + " frames, more than the " +
                               std::to_string(kMaxFrames) + " this reader accepts");
  }
  if (frames * layout.points > kMaxSamples) {
    file.fail(at(kFrames), std::to_string(frames) + " frames of " + std::to_string(layout.points) +
                               " markers exceed the " + std::to_string(kMaxSamples) +
                               " marker samples this reader accepts");
  }
}

// Decides what the data section holds (the rules at the top of this file), notes every
// disagreement and a data section shorter than claimed, and throws when it cannot be read.
// The layout returned counts in `frames` the frames to read: the claimed ones that are present.
DataLayout decide_layout(const C3dFile& file, double fps, std::vector<std::string>& notes) {
  const Claims frames = frame_claims(file);
  const Claims points = parameter_and_header(file, "markers", "POINT", "USED",
                                             file.header_word(2), "header word 2", 2);
  const Claims scale =
      parameter_and_header(file, "point scale (negative: float storage)", "POINT", "SCALE",
                           file.header_float(7), "header words 7-8", 12, false);
  const Claims start = parameter_and_header(file, "data start block", "POINT", "DATA_START",
                                            file.header_word(9), "header word 9", 16);
  const Claims analog = analog_claims(file, fps);
  if (scale.size() == 0) {
    file.fail(12, "the point scale factor is " + format_value(file.header_float(7)) +
                      " (expected a non-zero number)");
  }
  const LayoutClaims claims{&frames, &points, &scale, &start, &analog};
  const LayoutPick pick = choose_layout(claims, file.size());
  DataLayout layout = layout_of(claims, pick);
  const bool fits = layout.agreement(file.size()) == 2;
  for (std::size_t q = 0; q < claims.size(); ++q) {
    if (claims[q]->size() > 1) notes.push_back(claims[q]->disagreement(pick[q], fits));
  }
  refuse_unreadable(file, layout, claims, pick);

  const std::uint64_t present = layout.frames_present(file.size());
  if (layout.frames == 0) {
    notes.push_back("no frame count above 0 is stated: reading the " + std::to_string(present) +
                    " whole frames the data section holds");
    layout.frames = present;
  } else if (present < layout.frames) {
    notes.push_back("the data section holds " + std::to_string(present) + " whole frames, not the " +
                    std::to_string(layout.frames) + " claimed by " +
                    frames.sources(pick[kFrames]) + ": reading " + std::to_string(present));
    layout.frames = present;
  }
  return layout;
}

double unit_scale(const C3dFile& file, std::vector<std::string>& notes) {
  const Parameter* p = file.find("POINT", "UNITS");
  const std::vector<std::string> units = file.strings(p);
  std::string unit = units.empty() ? "" : units.front();
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (unit.empty()) {
    notes.push_back("POINT:UNITS absent: assumed millimetres");
    return 0.001;
  }
  if (unit == "mm") return 0.001;
  if (unit == "cm") return 0.01;
  if (unit == "m") return 1.0;
  if (unit == "in" || unit == "inch" || unit == "inches") return 0.0254;
  file.fail(p->data_at, "POINT:UNITS is '" + unit + "' (expected mm, cm, m or in)");
}

// The strings of POINT:<name> continued in <name>2, <name>3, ... as one list (the C3D user
// guide, "Additional POINT parameters": each holds at most 255); empty when absent.
std::vector<std::string> continued_strings(const C3dFile& file, const std::string& name) {
  std::vector<std::string> out = file.strings(file.find("POINT", name));
  for (int k = 2;; ++k) {
    const Parameter* more = file.find("POINT", name + std::to_string(k));
    if (more == nullptr) return out;
    const std::vector<std::string> extra = file.strings(more);
    out.insert(out.end(), extra.begin(), extra.end());
  }
}

// "*3" or "*3-*9": the names given to markers first..last (0-based) that have no label.
std::string unlabelled_names(std::size_t first, std::size_t last) {
  const std::string a = "*" + std::to_string(first);
  return first == last ? a : a + "-*" + std::to_string(last);
}

// One name per marker from POINT:LABELS, LABELS2, ...; a marker without a label (blank, or
// past the end of the labels) is named *N, its 0-based index, and a note says which lack one.
std::vector<std::string> marker_labels(const C3dFile& file, std::size_t points,
                                       std::vector<std::string>& notes) {
  std::vector<std::string> labels = continued_strings(file, "LABELS");
  if (labels.size() < points) {
    const std::string names = unlabelled_names(labels.size(), points - 1);
    notes.push_back(file.find("POINT", "LABELS") == nullptr
                        ? "no POINT:LABELS: the markers are named " + names
                        : "POINT:LABELS names " + std::to_string(labels.size()) + " of the " +
                              std::to_string(points) + " markers: the others are named " + names);
  }
  labels.resize(points);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (labels[k].empty()) labels[k] = "*" + std::to_string(k);
  }
  return labels;
}

// POINT:DESCRIPTIONS (continued like the labels) should describe every marker; a note when it
// describes fewer. labanseg keeps no descriptions: a short list only hints at shifted labels.
void check_descriptions(const C3dFile& file, std::size_t points, std::vector<std::string>& notes) {
  if (file.find("POINT", "DESCRIPTIONS") == nullptr) return;
  const std::size_t described = continued_strings(file, "DESCRIPTIONS").size();
  if (described < points) {
    notes.push_back("POINT:DESCRIPTIONS describes " + std::to_string(described) + " of the " +
                    std::to_string(points) + " markers");
  }
}

// Rotation from a lab frame whose up axis is `axis` (0 X, 1 Y, 2 Z) with sign `sign` to Y-up.
Eigen::Matrix3d lab_to_y_up(int axis, int sign) {
  Eigen::Matrix3d m;
  if (axis == 1) {
    m = sign > 0 ? Eigen::Matrix3d::Identity()
                 : Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  } else if (axis == 2) {
    if (sign > 0)
      m << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // (x, y, z) -> (x, z, -y)
    else
      m << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // (x, y, z) -> (x, -z, y)
  } else {
    if (sign > 0)
      m << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // (x, y, z) -> (-y, x, z)
    else
      m << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // (x, y, z) -> (y, -x, z)
  }
  return m;
}

const char* axis_label(int axis, int sign) {
  static const char* const kLabels[2][3] = {{"-X", "-Y", "-Z"}, {"+X", "+Y", "+Z"}};
  return kLabels[sign > 0 ? 1 : 0][axis];
}

// Parses "+Z", "-y", "Z" into an axis and sign; false when it is none of these.
bool parse_axis(const std::string& text, int& axis, int& sign) {
  std::string s = text;
  sign = 1;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1 : 1;
    s = s.substr(1);
  }
  if (s.size() != 1) return false;
  const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  if (c < 'X' || c > 'Z') return false;
  axis = c - 'X';
  return true;
}

// Chooses the lab up axis (see the rule at the top of this file). `lab` holds positions in
// metres, frame-major; `present` the matching mask.
void detect_up_axis(const C3dFile& file, const std::vector<std::string>& labels,
                    const std::vector<Eigen::Vector3d>& lab,
                    const std::vector<std::uint8_t>& present, int frames, int& axis, int& sign,
                    std::string& how) {
  const std::vector<std::string> screen = file.strings(file.find("POINT", "Y_SCREEN"));
  if (!screen.empty() && parse_axis(screen.front(), axis, sign)) {
    how = "from POINT:Y_SCREEN";
    return;
  }
  std::vector<std::string_view> names(labels.begin(), labels.end());
  RoleMap roles;
  detect_roles(Span<const std::string_view>(names.data(), names.size()), roles);
  const auto joints_of = [&](std::initializer_list<JointRole> wanted) {
    std::vector<int> out;
    for (JointRole role : wanted) {
      const int r = static_cast<int>(role);
      for (int k = 0; k < roles.count[r]; ++k) out.push_back(roles.joint[r][k]);
    }
    return out;
  };
  std::vector<int> upper = joints_of({JointRole::kHead});
  const char* upper_name = "head";
  if (upper.empty()) upper = joints_of({JointRole::kSternum}), upper_name = "sternum";
  std::vector<int> lower = joints_of({JointRole::kLeftAnkle, JointRole::kRightAnkle});
  const char* lower_name = "ankle";
  if (lower.empty()) lower = joints_of({JointRole::kPelvis}), lower_name = "pelvis";
  axis = 2;
  sign = 1;
  how = "assumed (no head and ankle markers to tell)";
  if (upper.empty() || lower.empty()) return;
  const std::size_t n = labels.size();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int used = 0;
  for (int f = 0; f < frames; ++f) {
    const std::size_t row = static_cast<std::size_t>(f) * n;
    const auto mean = [&](const std::vector<int>& js, Eigen::Vector3d& out) {
      out.setZero();
      for (int j : js) {
        if (!present[row + static_cast<std::size_t>(j)]) return false;
        out += lab[row + static_cast<std::size_t>(j)];
      }
      out /= static_cast<double>(js.size());
      return true;
    };
    Eigen::Vector3d top, bottom;
    if (mean(upper, top) && mean(lower, bottom)) {
      sum += top - bottom;
      ++used;
    }
  }
  if (used == 0) return;
  const Eigen::Vector3d d = sum / used;
  Eigen::Index k = 0;
  d.cwiseAbs().maxCoeff(&k);
  // One axis must carry most of the offset (a person lying down gives no clear answer).
  if (std::abs(d[k]) < 0.1 || std::abs(d[k]) < 0.8 * d.norm()) {
    how = "assumed (the head-to-ankle offset has no dominant axis)";
    return;
  }
  axis = static_cast<int>(k);
  sign = d[k] > 0 ? 1 : -1;
  char metres[32];
  std::snprintf(metres, sizeof metres, "%.2f", std::abs(d[k]));
  how = std::string("from the ") + upper_name + " markers sitting " + metres + " m above the " +
        lower_name + " markers";
}

// Fills or holds the missing runs of marker `j` (see c3d_loader.h) and records them in
// `gaps`. `pos` and `present` are frame-major with `n` markers per frame.
void close_gaps(int j, int frames, std::size_t n, std::vector<Eigen::Vector3d>& pos,
                std::vector<std::uint8_t>& present, std::vector<Gap>& gaps) {
  const auto at = [&](int f) {
    return static_cast<std::size_t>(f) * n + static_cast<std::size_t>(j);
  };
  int f = 0;
  while (f < frames) {
    if (present[at(f)]) {
      ++f;
      continue;
    }
    const int first = f;
    while (f < frames && !present[at(f)]) ++f;
    const int last = f - 1;
    const int before = first - 1, after = last + 1;  // valid neighbours (when in range)
    const int length = last - first + 1;
    const bool interior = before >= 0 && after < frames;
    Gap gap{j, first, last, false};
    if (interior && length <= kMaxFilledGapFrames) {
      const Eigen::Vector3d a = pos[at(before)], b = pos[at(after)];
      for (int g = first; g <= last; ++g) {
        const double t = static_cast<double>(g - before) / static_cast<double>(after - before);
        pos[at(g)] = a + t * (b - a);
        present[at(g)] = 1;
      }
      gap.filled = true;
    } else {
      // Hold the nearest valid sample so nothing downstream reads garbage.
      for (int g = first; g <= last; ++g) {
        if (before < 0 && after >= frames) {
          pos[at(g)].setZero();
        } else if (before < 0 || (after < frames && after - g < g - before)) {
          pos[at(g)] = pos[at(after)];
        } else {
          pos[at(g)] = pos[at(before)];
        }
      }
    }
    gaps.push_back(gap);
  }
}

}  // namespace

Take parse_c3d(std::string_view bytes, const std::string& path) {
  const C3dFile file(bytes, path);
  const ByteReader& in = file.reader();
  std::vector<std::string> notes;

  const double fps = decide_rate(file, notes);
  const DataLayout layout = decide_layout(file, fps, notes);
  const int frames = static_cast<int>(layout.frames);
  const std::size_t n = static_cast<std::size_t>(layout.points);
  const bool float_storage = layout.float_storage();
  const double scale = std::abs(layout.scale);
  const std::uint64_t element = float_storage ? 4 : 2;

  const double to_metres = unit_scale(file, notes);
  const std::vector<std::string> labels = marker_labels(file, n, notes);
  check_descriptions(file, n, notes);

  // Read every sample in the lab frame, in metres.
  std::vector<Eigen::Vector3d> lab(n * static_cast<std::size_t>(frames));
  std::vector<std::uint8_t> present(lab.size(), 1);
  int nan_samples = 0;
  for (int f = 0; f < frames; ++f) {
    const std::size_t row = static_cast<std::size_t>(
        layout.data_at() + layout.frame_bytes() * static_cast<std::uint64_t>(f));
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t at = row + j * 4 * element;
      double x, y, z, residual;
      if (float_storage) {
        x = in.f32(at), y = in.f32(at + 4), z = in.f32(at + 8), residual = in.f32(at + 12);
      } else {
        x = in.i16(at) * scale, y = in.i16(at + 2) * scale, z = in.i16(at + 4) * scale;
        residual = in.i16(at + 6);
      }
      const std::size_t i = static_cast<std::size_t>(f) * n + j;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || std::isnan(residual)) {
        ++nan_samples;
        present[i] = 0;
      } else if (residual < 0.0) {
        present[i] = 0;
      } else {
        lab[i] = Eigen::Vector3d(x, y, z) * to_metres;
      }
    }
  }
  if (nan_samples > 0) {
    notes.push_back(std::to_string(nan_samples) +
                    " marker samples hold NaN or infinity: treated as missing");
  }

  int axis = 2, sign = 1;
  std::string how;
  detect_up_axis(file, labels, lab, present, frames, axis, sign, how);
  const Eigen::Matrix3d to_y_up = lab_to_y_up(axis, sign);
  for (Eigen::Vector3d& p : lab) p = to_y_up * p;

  Take take;
  take.source = path;
  take.format = TakeFormat::kC3d;
  take.fps = fps;
  take.frame_count = frames;
  for (std::size_t j = 0; j < n; ++j) {
    close_gaps(static_cast<int>(j), frames, n, lab, present, take.gaps);
  }
  std::sort(take.gaps.begin(), take.gaps.end(), [](const Gap& a, const Gap& b) {
    return a.first != b.first ? a.first < b.first : a.joint < b.joint;
  });
  take.skeleton.joints.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    Joint& joint = take.skeleton.joints[j];
    joint.name = labels[j];
    joint.parent = -1;
    joint.rest_translation = lab[j];
    joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
  }
  take.local.resize(lab.size());
  for (std::size_t i = 0; i < lab.size(); ++i) take.local[i].translation = lab[i];
  take.present = std::move(present);

  const std::string storage = float_storage ? "float" : "int16";
  const std::int64_t first_frame = first_frame_number(file);
  take.notes.push_back("C3D: " + std::to_string(n) + " markers, " + storage + " storage, " +
                       processor_name(file.processor()) + " processor, frames " +
                       std::to_string(first_frame) + "-" +
                       std::to_string(first_frame + frames - 1));
  take.notes.push_back(std::string("up axis ") + axis_label(axis, sign) + " " + how +
                       ", turned to Y-up");
  int filled = 0, open = 0;
  for (const Gap& g : take.gaps) (g.filled ? filled : open)++;
  if (!take.gaps.empty()) {
    take.notes.push_back(std::to_string(filled) + " gaps of at most " +
                         std::to_string(kMaxFilledGapFrames) + " frames interpolated, " +
                         std::to_string(open) + " left open (nearest sample held)");
  }
  take.notes.insert(take.notes.end(), notes.begin(), notes.end());
  validate_take(take);
  return take;
}

Take load_c3d(const std::string& path) {
  return parse_c3d(read_file_bytes(path), path);
}

}  // namespace labanseg
