// ASF skeleton + AMC motion reader (Acclaim format as written by VICON BodyBuilder for the CMU
// and HDM05 databases).
//
// [SECTION] Limits and units
// [SECTION] Text scanning: lines, tokens, numbers
// [SECTION] ASF: the skeleton description
// [SECTION] Take skeleton: joints, rest pose, per-joint conversion plan
// [SECTION] AMC: frames streamed into local transforms
// [SECTION] Public entry points
//
// Conversion to the take model (take.h: world_j = world_parent * [translation_j, rotation_j],
// a joint's position is the origin of its frame = the START of its ASF bone):
//
//   Every ASF bone b has an `axis` rotation C_b (world-aligned, composed in the order its
//   order string gives, "XYZ" = about x first, then y, then z: C = Rz * Ry * Rx for column
//   vectors) and a motion rotation M_b from its AMC values, composed in the order of its
//   `dof` line (dof "rx ry rz": M = Rz * Ry * Rx; dof "rz rx": M = Rx * Rz). Its global
//   rotation is G_b = G_parent * C_b * M_b * C_b^-1, and the END of the bone is
//   start_b + G_b * (direction_b * length_b). (CMU's AMC viewer and the public parsers
//   compute the same: C_parent^-1 * C_child between bone frames, M applied in the C frame.)
//   So in the take model: local.rotation_b = C_b * M_b * C_b^-1 and local.translation_b =
//   direction_p * length_p of the parent bone p (the parent's bone vector, expressed in the
//   parent's world-aligned rest frame, which G_parent then rotates). Children of the root start
//   at the root (the root has no length). Rest pose: M = identity, so rest_rotation is the
//   identity and rest_translation the parent's bone vector.
//
//   Root: `order` lists which values the AMC root line holds and in which order, and (ASF
//   spec: "order of transformation for root"; VICON: "sequence in which root rotations are
//   calculated about fixed, global axes") the order in which its rotations compose, exactly as
//   a bone's `dof` line does. The root `axis` string is the order of the `orientation`
//   pre-set, which plays the root's C (identity in every CMU/HDM05 file). Root translation =
//   `position` + the AMC TX TY TZ, in world axes.
//
//   Bone translation dofs (tx ty tz) move the bone's start in its C frame: translation_b +=
//   C_b * t. The `l` dof stretches the bone: its children start at direction * (length + l).
//   Neither occurs in CMU or HDM05 data.
//
//   Tips: every leaf bone (no children: head, lhand/lfingers, lthumb, ltoes, ...) gets an extra
//   joint "<bone>_end" at the bone's end, so the tips of hands, feet and head have positions.
//   It has no channels and identity local rotation. Joints are ordered depth-first from the
//   root (parents before children), a tip right after its bone.
#include "labanseg/authoring/io/asf_amc_loader.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace labanseg {
namespace {

// [SECTION] Limits and units

constexpr int kMaxBones = 1000;                     // bones in one ASF, root excluded
constexpr std::size_t kMaxJointSamples = 10000000;  // frames x joints of one take
constexpr std::size_t kMaxAsfBytes = std::size_t(16) << 20;
constexpr std::size_t kMaxAmcBytes = std::size_t(512) << 20;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// CMU's length rule (mocap.cs.cmu.edu FAQ): ASF `:units length 0.45` means that the file's
// lengths times 1/0.45 are inches, so metres = value / length_unit * 0.0254. This applies to
// bone lengths, the root `position`, the AMC root translations and bone tx/ty/tz/l values.
// (The 1994 Acclaim spec calls the unit a multiplier; every real file, CMU and HDM05, follows
// the CMU reading, which gives an 86.asf subject about 1.7 m tall.)
constexpr double kInchToMetre = 0.0254;

enum class Dof : std::uint8_t { kTx, kTy, kTz, kRx, kRy, kRz, kL };

const char* dof_name(Dof dof) {
  switch (dof) {
    case Dof::kTx:
      return "tx";
    case Dof::kTy:
      return "ty";
    case Dof::kTz:
      return "tz";
    case Dof::kRx:
      return "rx";
    case Dof::kRy:
      return "ry";
    case Dof::kRz:
      return "rz";
    case Dof::kL:
      return "l";
  }
  return "?";
}

// [SECTION] Text scanning: lines, tokens, numbers

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Printable excerpt of a token for messages (input may be random bytes).
std::string quoted(std::string_view token) {
  std::string s = "'";
  const std::size_t n = token.size() < 40 ? token.size() : 40;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  if (token.size() > n) s += "...";
  return s + "'";
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
// The ASF spec makes commas and parentheses whitespace too (limits "(-160.0 20.0)").
bool is_asf_separator(char c) {
  return is_blank(c) || c == ',' || c == '(' || c == ')';
}

// Splits a text into lines ('\n' or "\r\n"), drops '#' comments, counts lines from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // The next line without its terminator and comment; false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const std::size_t rest = text_.size() - pos_;
    const void* newline = std::memchr(begin, '\n', rest);
    const std::size_t length =
        newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - begin) : rest;
    pos_ += length + (newline ? 1 : 0);
    ++line_number_;
    line = std::string_view(begin, length);
    const void* hash = std::memchr(begin, '#', length);
    if (hash)
      line = line.substr(0, static_cast<std::size_t>(static_cast<const char*>(hash) - begin));
    return true;
  }
  std::int64_t line_number() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_number_ = 0;
};

// Next token of `line` starting at `pos` (advanced past it); empty at the end of the line.
template <bool (*IsSeparator)(char)>
std::string_view next_token(std::string_view line, std::size_t& pos) {
  while (pos < line.size() && IsSeparator(line[pos])) ++pos;
  const std::size_t start = pos;
  while (pos < line.size() && !IsSeparator(line[pos])) ++pos;
  return line.substr(start, pos - start);
}

enum class NumberStatus { kOk, kBad, kNonFinite };

// Clinger's fast path for the plain decimals mocap files hold ("-88.1261", "7.62852e-016"):
// a mantissa below 2^53 and a power of ten within 1e+-22 are both exact doubles, so one
// multiplication or division rounds correctly, as strtod would. False: use the full parser.
bool parse_plain_decimal(const char* p, const char* end, double& out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::uint64_t kMaxMantissa = std::uint64_t(1) << 53;
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  std::uint64_t mantissa = 0;
  int exponent = 0;
  bool digits = false;
  for (; p != end && *p >= '0' && *p <= '9'; ++p, digits = true) {
    mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p - '0');
    if (mantissa >= kMaxMantissa) return false;
  }
  if (p != end && *p == '.') {
    for (++p; p != end && *p >= '0' && *p <= '9'; ++p, digits = true, --exponent) {
      mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p - '0');
      if (mantissa >= kMaxMantissa) return false;
    }
  }
  if (!digits) return false;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    const bool negative_exponent = p != end && *p == '-';
    if (p != end && (*p == '-' || *p == '+')) ++p;
    int e = 0, e_digits = 0;
    for (; p != end && *p >= '0' && *p <= '9'; ++p) {
      if (++e_digits > 4) return false;
      e = e * 10 + (*p - '0');
    }
    if (e_digits == 0) return false;
    exponent += negative_exponent ? -e : e;
  }
  if (p != end || exponent < -22 || exponent > 22) return false;
  const double m = static_cast<double>(mantissa);
  const double value = exponent < 0 ? m / kPow10[-exponent] : m * kPow10[exponent];
  out = negative ? -value : value;
  return true;
}

// Parses a whole token as a decimal number (a leading '+' is allowed).
NumberStatus parse_number(std::string_view token, double& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && (*first == '-' || *first == '+')) return NumberStatus::kBad;
  }
  if (parse_plain_decimal(first, last, out)) return NumberStatus::kOk;
  const std::from_chars_result r = std::from_chars(first, last, out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == last) {
    // Overflow (1e999) or underflow (1e-999): strtod tells which, giving +-inf or ~0.
    char buffer[64];
    const std::size_t n = static_cast<std::size_t>(last - first);
    if (n >= sizeof buffer) return NumberStatus::kBad;
    std::memcpy(buffer, first, n);
    buffer[n] = '\0';
    out = std::strtod(buffer, nullptr);
  } else if (r.ec != std::errc() || r.ptr != last) {
    return NumberStatus::kBad;
  }
  return std::isfinite(out) ? NumberStatus::kOk : NumberStatus::kNonFinite;
}

// Asks Linux to back a freshly reserved buffer with huge pages where it can and to fault it in
// with one system call (best effort; both calls are hints whose failure changes nothing). On
// the virtual machines this project is built and benchmarked on a page fault costs ~10 us:
// touching the 11 MB of local transforms of 86_01 page by page took 46 ms of CPU, populating
// them 32 ms, huge pages 19 ms (median of 9 parses).
void prefault(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const std::uintptr_t page = 4096;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin) {
#if defined(MADV_HUGEPAGE)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

// [SECTION] ASF: the skeleton description

struct AsfBone {
  std::string name;
  std::int64_t line = 0;                                // line of its `name` (root: `:root`)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit vector (or zero)
  double length = 0.0;                                  // file length units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();       // file angle units, x y z
  std::array<int, 3> axis_order{{0, 1, 2}};             // axes in the order they apply
  std::vector<Dof> dofs;                                // AMC value order
  int parent = -1;                                      // bone index, -1 for the root
  std::vector<int> children;
};

struct AsfSkeleton {
  double length_unit = 1.0;  // `:units length`
  bool angles_in_degrees = true;
  bool length_unit_given = false;
  std::vector<AsfBone> bones;                               // bones[0] is the root
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // file length units
  std::vector<std::string> notes;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, const std::string& path) : reader_(text), path_(path) {}

  AsfSkeleton parse() {
    AsfSkeleton& s = skeleton_;
    s.bones.emplace_back();
    s.bones[0].name = "root";
    bool any = false, root = false, bonedata = false, hierarchy = false, units = false;
    while (read_line()) {
      any = true;
      const std::string_view key = tokens_[0];
      if (key[0] != ':') {
        fail(
            "expected a ':' keyword (:version, :name, :units, :documentation, :root, "
            ":bonedata, :hierarchy), found " +
            quoted(key));
      }
      if (iequals(key, ":version") || iequals(key, ":name")) continue;
      if (iequals(key, ":units")) {
        once(units, key);
        parse_units();
      } else if (iequals(key, ":documentation") || iequals(key, ":skin")) {
        skip_to_next_keyword();
      } else if (iequals(key, ":root")) {
        once(root, key);
        parse_root();
      } else if (iequals(key, ":bonedata")) {
        once(bonedata, key);
        parse_bonedata();
      } else if (iequals(key, ":hierarchy")) {
        once(hierarchy, key);
        if (!bonedata) fail(":hierarchy before :bonedata (the bones must be defined first)");
        parse_hierarchy();
      } else {
        fail("unknown section " + quoted(key) +
             " (expected :version, :name, :units, "
             ":documentation, :root, :bonedata or :hierarchy)");
      }
    }
    const std::int64_t end = reader_.line_number();
    if (!any) throw InputError::in_file(path_, "empty file (expected an ASF skeleton)");
    if (!root) throw InputError::at_line(path_, end, "file ends without a :root section");
    if (!bonedata) throw InputError::at_line(path_, end, "file ends without a :bonedata section");
    if (s.bones.size() > 1 && !hierarchy) {
      throw InputError::at_line(path_, end, "file ends without a :hierarchy section");
    }
    for (const AsfBone& bone : s.bones) {
      if (&bone != &s.bones[0] && bone.parent < 0) {
        throw InputError::at_line(
            path_, bone.line,
            "bone '" + bone.name + "' is not connected to the root in :hierarchy");
      }
    }
    if (!s.length_unit_given) {
      s.notes.push_back("ASF has no ':units length'; assumed 1 (file lengths in inches)");
    }
    return std::move(s);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError::at_line(path_, line_, message);
  }

  void once(bool& seen, std::string_view key) {
    if (seen) fail("second " + std::string(key) + " section");
    seen = true;
  }

  // Reads the next non-empty line into tokens_; false at the end of the file. A line given
  // back with unread() is returned again first.
  bool read_line() {
    if (unread_) {
      unread_ = false;
      return true;
    }
    std::string_view line;
    while (reader_.next(line)) {
      line_ = reader_.line_number();
      tokens_.clear();
      std::size_t pos = 0;
      while (pos < line.size() && is_blank(line[pos])) ++pos;
      starts_with_paren_ = pos < line.size() && line[pos] == '(';
      for (;;) {
        const std::string_view token = next_token<is_asf_separator>(line, pos);
        if (token.empty()) break;
        if (tokens_.size() > kMaxBones + 8) fail("line has too many fields");
        tokens_.push_back(token);
      }
      if (!tokens_.empty()) return true;
    }
    return false;
  }
  void unread() { unread_ = true; }
  bool at_keyword() const { return tokens_[0][0] == ':'; }

  double number(std::size_t index, const char* what) const {
    if (index >= tokens_.size()) fail(std::string("missing ") + what);
    double value = 0.0;
    switch (parse_number(tokens_[index], value)) {
      case NumberStatus::kOk:
        return value;
      case NumberStatus::kNonFinite:
        fail(std::string(what) + " " + quoted(tokens_[index]) + " is not finite");
      case NumberStatus::kBad:
        break;
    }
    fail("bad number " + quoted(tokens_[index]) + " for " + what);
  }
  void expect_fields(std::size_t count, const char* usage) const {
    if (tokens_.size() != count) {
      fail("expected '" + std::string(usage) + "', found " + std::to_string(tokens_.size() - 1) +
           " value(s) after " + quoted(tokens_[0]));
    }
  }
  Eigen::Vector3d vector3(const char* what, const char* usage) const {
    expect_fields(4, usage);
    return {number(1, what), number(2, what), number(3, what)};
  }

  // "XYZ", "zyx", ...: the axes in the order their rotations apply.
  std::array<int, 3> axis_order(std::string_view token) const {
    std::array<int, 3> order{{-1, -1, -1}};
    bool used[3] = {false, false, false};
    if (token.size() == 3) {
      for (std::size_t i = 0; i < 3; ++i) {
        const char c = token[i];
        const int axis = (c == 'x' || c == 'X')   ? 0
                         : (c == 'y' || c == 'Y') ? 1
                         : (c == 'z' || c == 'Z') ? 2
                                                  : -1;
        if (axis < 0 || used[axis]) break;
        used[axis] = true;
        order[i] = axis;
      }
    }
    if (order[2] < 0)
      fail("bad axis order " + quoted(token) + " (expected XYZ, XZY, YXZ, YZX, ZXY or ZYX)");
    return order;
  }

  // The dof tokens after the first field: tx ty tz rx ry rz (any case), and l for a bone's
  // `dof` line (a root `order` line has no l); each at most once, in AMC value order.
  std::vector<Dof> dof_list(bool bone) const {
    static const char* const kNames[] = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
    const int count = bone ? 7 : 6;
    std::vector<Dof> dofs;
    for (std::size_t i = 1; i < tokens_.size(); ++i) {
      int found = -1;
      for (int k = 0; k < count; ++k) {
        if (iequals(tokens_[i], kNames[k])) found = k;
      }
      if (found < 0) {
        fail(bone ? "unknown dof " + quoted(tokens_[i]) + " (expected tx ty tz rx ry rz l)"
                  : "unknown root order token " + quoted(tokens_[i]) +
                        " (expected TX TY TZ RX RY RZ)");
      }
      for (Dof d : dofs) {
        if (d == static_cast<Dof>(found)) fail(quoted(tokens_[i]) + " is listed twice");
      }
      dofs.push_back(static_cast<Dof>(found));
    }
    return dofs;
  }

  void skip_to_next_keyword() {
    while (read_line()) {
      if (at_keyword()) {
        unread();
        return;
      }
    }
  }

  void parse_units() {
    while (read_line()) {
      if (at_keyword()) {
        unread();
        return;
      }
      const std::string_view key = tokens_[0];
      if (iequals(key, "mass")) {
        expect_fields(2, "mass VALUE");
        number(1, "mass");
      } else if (iequals(key, "length")) {
        expect_fields(2, "length VALUE");
        const double unit = number(1, "length unit");
        if (!(unit > 0.0)) fail("length unit " + quoted(tokens_[1]) + " must be positive");
        skeleton_.length_unit = unit;
        skeleton_.length_unit_given = true;
      } else if (iequals(key, "angle")) {
        expect_fields(2, "angle deg|rad");
        if (iequals(tokens_[1], "deg")) {
          skeleton_.angles_in_degrees = true;
        } else if (iequals(tokens_[1], "rad")) {
          skeleton_.angles_in_degrees = false;
        } else {
          fail("angle unit " + quoted(tokens_[1]) + " is neither 'deg' nor 'rad'");
        }
      } else {
        skeleton_.notes.push_back("ASF unit " + quoted(key) + " ignored");
      }
    }
  }

  void parse_root() {
    AsfBone& root = skeleton_.bones[0];
    root.line = line_;
    bool have_order = false;
    while (read_line()) {
      if (at_keyword()) {
        unread();
        break;
      }
      const std::string_view key = tokens_[0];
      if (iequals(key, "order")) {
        root.dofs = dof_list(false);
        have_order = true;
      } else if (iequals(key, "axis")) {
        expect_fields(2, "axis XYZ");
        root.axis_order = axis_order(tokens_[1]);
      } else if (iequals(key, "position")) {
        skeleton_.root_position = vector3("root position", "position X Y Z");
      } else if (iequals(key, "orientation")) {
        root.axis = vector3("root orientation", "orientation X Y Z");
      } else {
        fail("unknown :root field " + quoted(key) +
             " (expected order, axis, position, orientation)");
      }
    }
    if (!have_order) {
      throw InputError::at_line(path_, root.line,
                                ":root has no 'order' line (e.g. order TX TY TZ RX RY RZ)");
    }
  }

  void parse_bonedata() {
    while (read_line()) {
      if (at_keyword()) {
        unread();
        return;
      }
      if (!iequals(tokens_[0], "begin"))
        fail("expected 'begin' of a bone, found " + quoted(tokens_[0]));
      if (static_cast<int>(skeleton_.bones.size()) > kMaxBones) {
        fail("more than " + std::to_string(kMaxBones) + " bones");
      }
      parse_bone();
    }
  }

  void parse_bone() {
    const std::int64_t begin_line = line_;
    const std::string begun = " in the bone begun at line " + std::to_string(begin_line);
    AsfBone bone;
    bool have_direction = false, have_length = false, in_limits = false;
    for (;;) {
      if (!read_line()) {
        throw InputError::at_line(path_, reader_.line_number(),
                                  "file ends" + begun + " (expected 'end')");
      }
      if (in_limits && starts_with_paren_) {
        check_limits(0);
        continue;
      }
      in_limits = false;
      const std::string_view key = tokens_[0];
      if (at_keyword()) fail(quoted(key) + begun + " (expected 'end' first)");
      if (iequals(key, "end")) break;
      if (iequals(key, "begin")) fail("'begin'" + begun + " (expected 'end' first)");
      if (iequals(key, "id")) {
        expect_fields(2, "id N");
      } else if (iequals(key, "name")) {
        expect_fields(2, "name NAME");
        bone.name = std::string(tokens_[1]);
        bone.line = line_;
        for (const AsfBone& other : skeleton_.bones) {
          if (other.name == bone.name) {
            fail("bone name " + quoted(tokens_[1]) +
                 (&other == &skeleton_.bones[0] ? " is reserved for the root"
                                                : " is defined twice"));
          }
        }
      } else if (iequals(key, "direction")) {
        bone.direction = vector3("direction", "direction X Y Z");
        have_direction = true;
      } else if (iequals(key, "length")) {
        expect_fields(2, "length VALUE");
        bone.length = number(1, "length");
        if (bone.length < 0.0) fail("bone length " + quoted(tokens_[1]) + " is negative");
        have_length = true;
      } else if (iequals(key, "axis")) {
        expect_fields(5, "axis X Y Z ORDER");
        bone.axis = {number(1, "axis angle"), number(2, "axis angle"), number(3, "axis angle")};
        bone.axis_order = axis_order(tokens_[4]);
      } else if (iequals(key, "dof")) {
        bone.dofs = dof_list(true);
      } else if (iequals(key, "limits")) {
        check_limits(1);
        in_limits = true;
      } else if (iequals(key, "bodymass") || iequals(key, "cofmass")) {
        expect_fields(2, "bodymass|cofmass VALUE");
        number(1, "mass");
      } else {
        fail("unknown bone field " + quoted(key) +
             " (expected id, name, direction, length, "
             "axis, dof, limits, bodymass, cofmass or end)");
      }
    }
    const char* missing = bone.name.empty() ? "name"
                          : !have_direction ? "direction"
                          : !have_length    ? "length"
                                            : nullptr;
    if (missing) {
      throw InputError::at_line(path_, begin_line, std::string("bone has no '") + missing + "'");
    }
    const double norm = bone.direction.norm();
    if (norm > 0.0) bone.direction /= norm;
    skeleton_.bones.push_back(std::move(bone));
  }

  // Limits are ranges "(min max)", min/max a number or [+-]inf: checked, then ignored.
  void check_limits(std::size_t first) const {
    for (std::size_t i = first; i < tokens_.size(); ++i) {
      std::string_view t = tokens_[i];
      if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.remove_prefix(1);
      if (iequals(t, "inf")) continue;
      double v = 0.0;
      if (parse_number(tokens_[i], v) != NumberStatus::kOk) fail("bad limit " + quoted(tokens_[i]));
    }
  }

  int bone_index(std::string_view name) const {
    for (std::size_t b = 0; b < skeleton_.bones.size(); ++b) {
      if (skeleton_.bones[b].name == name) return static_cast<int>(b);
    }
    fail("bone " + quoted(name) + " in :hierarchy is not defined in :bonedata");
  }

  void parse_hierarchy() {
    if (!read_line() || !iequals(tokens_[0], "begin")) {
      throw InputError::at_line(path_, reader_.line_number(), "expected 'begin' after :hierarchy");
    }
    const std::int64_t begin_line = line_;
    std::vector<AsfBone>& bones = skeleton_.bones;
    for (;;) {
      if (!read_line()) {
        throw InputError::at_line(path_, reader_.line_number(),
                                  "file ends in the :hierarchy begun at line " +
                                      std::to_string(begin_line) + " (expected 'end')");
      }
      if (iequals(tokens_[0], "end")) break;
      if (at_keyword()) {
        fail(quoted(tokens_[0]) + " in the :hierarchy begun at line " + std::to_string(begin_line) +
             " (expected 'end' first)");
      }
      const int parent = bone_index(tokens_[0]);
      for (std::size_t i = 1; i < tokens_.size(); ++i) {
        const int child = bone_index(tokens_[i]);
        if (child == 0) fail("the root cannot be a child (of " + quoted(tokens_[0]) + ")");
        AsfBone& c = bones[static_cast<std::size_t>(child)];
        if (c.parent >= 0) {
          fail("bone " + quoted(tokens_[i]) + " already has parent '" +
               bones[static_cast<std::size_t>(c.parent)].name + "'");
        }
        c.parent = parent;
        bones[static_cast<std::size_t>(parent)].children.push_back(child);
      }
    }
    // A parent cycle never reaches the root; detect it here so the depth-first walk stays finite.
    for (std::size_t b = 1; b < bones.size(); ++b) {
      int p = bones[b].parent;
      std::size_t steps = 0;
      while (p > 0 && steps++ <= bones.size()) p = bones[static_cast<std::size_t>(p)].parent;
      if (p > 0) {
        throw InputError::at_line(
            path_, begin_line, "bone '" + bones[b].name + "' is in a parent cycle in :hierarchy");
      }
    }
  }

  LineReader reader_;
  const std::string& path_;
  AsfSkeleton skeleton_;
  std::vector<std::string_view> tokens_;
  std::int64_t line_ = 0;
  bool unread_ = false;
  bool starts_with_paren_ = false;
};

// [SECTION] Take skeleton: joints, rest pose, per-joint conversion plan

Eigen::Quaterniond axis_rotation(int axis, double radians) {
  const double h = 0.5 * radians;
  const double s = std::sin(h);
  return Eigen::Quaterniond(std::cos(h), axis == 0 ? s : 0.0, axis == 1 ? s : 0.0,
                            axis == 2 ? s : 0.0);
}

// How one take joint is computed from the AMC values of a frame.
struct JointPlan {
  int bone = 0;  // ASF bone (0 = root); for a tip, the leaf bone it ends
  bool tip = false;
  int length_bone = -1;  // bone whose vector (direction * (length + l)) is the translation
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // rest translation, metres
  Eigen::Quaterniond c = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond c_inv = Eigen::Quaterniond::Identity();
};

struct BonePlan {
  std::size_t value_offset = 0;                      // first of its values in a frame's value array
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();  // direction * length, metres
};

struct Conversion {
  std::vector<JointPlan> joints;
  std::vector<BonePlan> bones;
  std::size_t value_count = 0;  // AMC values of a fully specified frame
  double length_scale = 1.0;    // file length units -> metres
};

Channel channel_of(Dof dof) {
  switch (dof) {
    case Dof::kTx:
      return Channel::kXposition;
    case Dof::kTy:
      return Channel::kYposition;
    case Dof::kTz:
      return Channel::kZposition;
    case Dof::kRx:
      return Channel::kXrotation;
    case Dof::kRy:
      return Channel::kYrotation;
    default:
      return Channel::kZrotation;
  }
}

Conversion build_skeleton(const AsfSkeleton& asf, Skeleton& skeleton,
                          std::vector<std::string>& notes) {
  Conversion conv;
  conv.length_scale = kInchToMetre / asf.length_unit;
  const double angle_scale = asf.angles_in_degrees ? kDegToRad : 1.0;
  conv.bones.resize(asf.bones.size());
  for (std::size_t b = 0; b < asf.bones.size(); ++b) {
    conv.bones[b].value_offset = conv.value_count;
    conv.value_count += asf.bones[b].dofs.size();
    conv.bones[b].vector = asf.bones[b].direction * (asf.bones[b].length * conv.length_scale);
  }
  // Depth-first walk from the root, children in :hierarchy order; a tip after each leaf.
  struct Item {
    int bone;
    int parent_joint;
  };
  std::vector<Item> stack{{0, -1}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const AsfBone& bone = asf.bones[static_cast<std::size_t>(item.bone)];
    JointPlan plan;
    plan.bone = item.bone;
    plan.length_bone = bone.parent > 0 ? bone.parent : -1;
    plan.base = item.bone == 0 ? Eigen::Vector3d(asf.root_position * conv.length_scale)
                : plan.length_bone > 0
                    ? conv.bones[static_cast<std::size_t>(plan.length_bone)].vector
                    : Eigen::Vector3d::Zero();
    Eigen::Quaterniond c = Eigen::Quaterniond::Identity();
    for (int axis : bone.axis_order) c = axis_rotation(axis, bone.axis[axis] * angle_scale) * c;
    plan.c = c;
    plan.c_inv = c.conjugate();
    Joint joint;
    joint.name = bone.name;
    joint.parent = item.parent_joint;
    joint.rest_translation = plan.base;
    for (Dof d : bone.dofs) {
      if (d != Dof::kL) joint.channels.push_back(channel_of(d));
    }
    const int index = skeleton.joint_count();
    skeleton.joints.push_back(std::move(joint));
    conv.joints.push_back(plan);
    if (bone.children.empty() && item.bone != 0) {
      const std::string tip_name = bone.name + "_end";
      bool clash = false;
      for (const AsfBone& other : asf.bones) clash = clash || other.name == tip_name;
      if (clash) {
        notes.push_back("no tip joint for bone '" + bone.name + "': a bone is called '" + tip_name +
                        "'");
      } else {
        Joint tip;
        tip.name = tip_name;
        tip.parent = index;
        tip.rest_translation = conv.bones[static_cast<std::size_t>(item.bone)].vector;
        skeleton.joints.push_back(std::move(tip));
        JointPlan tip_plan;
        tip_plan.bone = item.bone;
        tip_plan.tip = true;
        tip_plan.length_bone = item.bone;
        tip_plan.base = skeleton.joints.back().rest_translation;
        conv.joints.push_back(tip_plan);
      }
    }
    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) {
      stack.push_back({*it, index});
    }
  }
  return conv;
}

// [SECTION] AMC: frames streamed into local transforms

class AmcReader {
 public:
  AmcReader(std::string_view text, const std::string& path, const AsfSkeleton& asf,
            const Conversion& conv, Take& take)
      : text_(text), reader_(text), path_(path), asf_(asf), conv_(conv), take_(take) {
    for (std::size_t b = 0; b < asf.bones.size(); ++b) {
      by_name_.emplace(std::string_view(asf.bones[b].name), static_cast<int>(b));
    }
    values_.assign(conv.value_count, 0.0);
    extra_length_.assign(asf.bones.size(), 0.0);
    seen_.assign(asf.bones.size(), 0);
    angle_scale_ = asf.angles_in_degrees ? kDegToRad : 1.0;
  }

  void read() {
    reserve_frames();
    std::string_view line;
    bool any = false, in_frame = false, angle_unit_given = false;
    std::int64_t frame_number = 0;
    while (reader_.next(line)) {
      std::size_t pos = 0;
      const std::string_view first = next_token<is_blank>(line, pos);
      if (first.empty()) continue;
      any = true;
      line_ = reader_.line_number();
      if (first[0] == ':') {
        if (in_frame) fail("keyword " + quoted(first) + " after the first frame");
        if (iequals(first, ":DEGREES")) {
          angle_scale_ = kDegToRad;
          angle_unit_given = true;
        } else if (iequals(first, ":RADIANS")) {
          angle_scale_ = 1.0;
          angle_unit_given = true;
        } else if (!iequals(first, ":FULLY-SPECIFIED")) {
          fail("unknown AMC keyword " + quoted(first) +
               " (expected :FULLY-SPECIFIED, :DEGREES or :RADIANS)");
        }
        continue;
      }
      if (is_frame_number(first, line, pos)) {
        std::int64_t n = 0;
        const std::from_chars_result r =
            std::from_chars(first.data(), first.data() + first.size(), n);
        if (r.ec != std::errc() || n > 1000000000)
          fail("frame number " + quoted(first) + " is too large");
        if (in_frame) {
          if (n != frame_number + 1) {
            fail("frame number " + std::to_string(n) + ", expected " +
                 std::to_string(frame_number + 1) + " (frames must be numbered consecutively)");
          }
          finish_frame();
        } else if (n != 1) {
          take_.notes.push_back("AMC frames are numbered from " + std::to_string(n));
        }
        frame_number = n;
        in_frame = true;
        continue;
      }
      if (!in_frame) fail("expected a frame number before bone values, found " + quoted(first));
      read_bone_line(first, line, pos, frame_number);
    }
    if (!any) throw InputError::in_file(path_, "empty file (expected AMC motion)");
    if (!in_frame) {
      throw InputError::at_line(path_, reader_.line_number(),
                                "file ends before the first frame number");
    }
    finish_frame();
    if (!angle_unit_given) {
      take_.notes.push_back(std::string("AMC has no :DEGREES/:RADIANS; used the ASF angle unit (") +
                            (asf_.angles_in_degrees ? "deg" : "rad") + ")");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError::at_line(path_, line_, message);
  }

  static bool is_frame_number(std::string_view first, std::string_view line, std::size_t pos) {
    for (char c : first) {
      if (c < '0' || c > '9') return false;
    }
    return next_token<is_blank>(line, pos).empty();
  }

  int find_bone(std::string_view name) {
    // Bones come in the same order every frame: try the previous frame's bone at this line.
    const std::size_t guess = next_order_.size();
    if (guess < order_.size() && asf_.bones[static_cast<std::size_t>(order_[guess])].name == name) {
      return order_[guess];
    }
    const auto it = by_name_.find(name);
    if (it == by_name_.end()) {
      fail("bone " + quoted(name) + " is not in the ASF skeleton");
    }
    return it->second;
  }

  void read_bone_line(std::string_view name, std::string_view line, std::size_t pos,
                      std::int64_t frame_number) {
    const int b = find_bone(name);
    next_order_.push_back(b);
    const std::size_t bi = static_cast<std::size_t>(b);
    if (seen_[bi])
      fail("bone '" + asf_.bones[bi].name + "' appears twice in frame " +
           std::to_string(frame_number));
    seen_[bi] = 1;
    const std::vector<Dof>& dofs = asf_.bones[bi].dofs;
    double* out = values_.data() + conv_.bones[bi].value_offset;
    std::size_t found = 0;
    for (;; ++found) {
      const std::string_view token = next_token<is_blank>(line, pos);
      if (token.empty()) break;
      if (found >= dofs.size()) continue;  // counted for the message below
      switch (parse_number(token, out[found])) {
        case NumberStatus::kOk:
          break;
        case NumberStatus::kNonFinite:
          fail("value " + quoted(token) + " of bone '" + asf_.bones[bi].name + "' is not finite");
        case NumberStatus::kBad:
          fail("bad number " + quoted(token) + " for bone '" + asf_.bones[bi].name + "' (value " +
               std::to_string(found + 1) + " of " + std::to_string(dofs.size()) + ")");
      }
    }
    if (found != dofs.size()) {
      std::string names;
      for (Dof d : dofs) names += std::string(names.empty() ? "" : " ") + dof_name(d);
      fail("bone '" + asf_.bones[bi].name + "': found " + std::to_string(found) +
           (found == 1 ? " value, expected " : " values, expected ") + std::to_string(dofs.size()) +
           (dofs.empty() ? " (it has no dof)" : " (dof " + names + ")"));
    }
  }

  // Counts the frame-number lines first (a quick scan), so that an absurd frame count fails
  // before anything is allocated and the local transforms are reserved exactly.
  void reserve_frames() {
    const std::size_t joints = static_cast<std::size_t>(take_.skeleton.joint_count());
    const std::size_t max_frames = kMaxJointSamples / joints;
    LineReader scan(text_);
    std::string_view line;
    std::size_t frames = 0;
    while (scan.next(line)) {
      std::size_t pos = 0;
      const std::string_view first = next_token<is_blank>(line, pos);
      if (first.empty() || !is_frame_number(first, line, pos)) continue;
      if (++frames > max_frames) {
        throw InputError::at_line(path_, scan.line_number(),
                                  "more than " + std::to_string(max_frames) + " frames (" +
                                      std::to_string(kMaxJointSamples) +
                                      " joint samples) for this skeleton");
      }
    }
    take_.local.reserve(frames * joints);
    prefault(take_.local.data(), take_.local.capacity() * sizeof(LocalTransform));
  }

  // Converts the values of the frame just read into one frame of local transforms.
  void finish_frame() {
    const double length_scale = conv_.length_scale;
    for (const JointPlan& plan : conv_.joints) {
      const std::size_t bi = static_cast<std::size_t>(plan.bone);
      LocalTransform l;
      l.translation = plan.base;
      if (plan.length_bone > 0 &&
          extra_length_[static_cast<std::size_t>(plan.length_bone)] != 0.0) {
        const std::size_t lb = static_cast<std::size_t>(plan.length_bone);
        l.translation += asf_.bones[lb].direction * (extra_length_[lb] * length_scale);
      }
      if (!plan.tip) {  // a tip keeps the identity rotation
        const std::vector<Dof>& dofs = asf_.bones[bi].dofs;
        const double* v = values_.data() + conv_.bones[bi].value_offset;
        Eigen::Quaterniond m = Eigen::Quaterniond::Identity();
        Eigen::Vector3d t = Eigen::Vector3d::Zero();
        double extra = 0.0;
        for (std::size_t k = 0; k < dofs.size(); ++k) {
          switch (dofs[k]) {
            case Dof::kTx:
              t.x() = v[k] * length_scale;
              break;
            case Dof::kTy:
              t.y() = v[k] * length_scale;
              break;
            case Dof::kTz:
              t.z() = v[k] * length_scale;
              break;
            case Dof::kRx:
              m = axis_rotation(0, v[k] * angle_scale_) * m;
              break;
            case Dof::kRy:
              m = axis_rotation(1, v[k] * angle_scale_) * m;
              break;
            case Dof::kRz:
              m = axis_rotation(2, v[k] * angle_scale_) * m;
              break;
            case Dof::kL:
              extra = v[k];
              break;
          }
        }
        extra_length_[bi] = extra;
        if (bi == 0) {
          l.translation += t;  // root translation is in world axes
        } else if (!t.isZero()) {
          l.translation += plan.c * t;
        }
        l.rotation = plan.c * m * plan.c_inv;
      }
      take_.local.push_back(l);
    }
    ++take_.frame_count;
    std::fill(values_.begin(), values_.end(), 0.0);
    std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
    order_.swap(next_order_);
    next_order_.clear();
  }

  std::string_view text_;
  LineReader reader_;
  const std::string& path_;
  const AsfSkeleton& asf_;
  const Conversion& conv_;
  Take& take_;
  std::unordered_map<std::string_view, int> by_name_;
  std::vector<double> values_;           // AMC values of the frame being read, file units
  std::vector<double> extra_length_;     // per bone, its `l` value on the frame being converted
  std::vector<std::uint8_t> seen_;       // per bone, 1 once it has a line in this frame
  std::vector<int> order_, next_order_;  // bone order of the previous / current frame
  double angle_scale_ = kDegToRad;
  std::int64_t line_ = 0;
};

}  // namespace

// [SECTION] Public entry points

Take parse_asf_amc(std::string_view asf_text, const std::string& asf_path,
                   std::string_view amc_text, const std::string& amc_path, double amc_fps) {
  const AsfSkeleton asf = AsfParser(asf_text, asf_path).parse();
  Take take;
  take.source = amc_path;
  take.format = TakeFormat::kAsfAmc;
  take.fps = amc_fps;
  take.notes = asf.notes;
  const Conversion conv = build_skeleton(asf, take.skeleton, take.notes);
  AmcReader(amc_text, amc_path, asf, conv, take).read();
  if (asf.length_unit_given) {
    char unit[32];
    std::snprintf(unit, sizeof unit, "%g", asf.length_unit);
    take.notes.push_back(std::string("lengths: ASF length unit ") + unit +
                         " (CMU rule: metres = value / unit * 0.0254)");
  }
  validate_take(take);
  return take;
}

Take load_asf_amc(const std::string& asf_path, const std::string& amc_path, double amc_fps) {
  const std::string asf = read_file_bytes(asf_path, kMaxAsfBytes);
  const std::string amc = read_file_bytes(amc_path, kMaxAmcBytes);
  return parse_asf_amc(asf, asf_path, amc, amc_path, amc_fps);
}

}  // namespace labanseg
