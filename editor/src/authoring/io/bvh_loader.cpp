// BVH reader (Biovision Hierarchy): a hand-written tokenizer over the whole text, then the
// HIERARCHY block (joints, offsets, channels) and the MOTION block (one row of values per frame).
//
// [SECTION] Limits and conventions
// [SECTION] Tokenizer
// [SECTION] Numbers
// [SECTION] Hierarchy
// [SECTION] Units
// [SECTION] Motion
// [SECTION] Entry points
#include "labanseg/authoring/io/bvh_loader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

// ---------------------------------------------------------------------------------------------
// [SECTION] Limits and conventions
// ---------------------------------------------------------------------------------------------
//
// Local transform of a joint on a frame:
//   translation = (Xposition, Yposition, Zposition) * unit_scale when the joint has position
//     channels (one it lacks counts as 0), for the root as for any other joint: the position
//     channels are the joint's local translation and REPLACE its OFFSET;
//   translation = OFFSET * unit_scale when it has none.
//   Why replace: files that put 6 channels on every joint (Bandai-Namco's dataset, MotionBuilder
//   exports) write each joint's position channels equal to its OFFSET on every frame, and
//   Blender's BVH importer (io_anim_bvh: location = channels - rest head) reads them as the
//   translation; adding them to the OFFSET, as three.js' BVHLoader does, makes every bone twice
//   its length. The two rules agree for the usual file (only the root has position channels and
//   its OFFSET is zero). Checked against Blender by tests/blender/bvh_fk_check.py.
//   Fallback: a non-root joint whose position channels are 0 on every frame while its OFFSET is
//   not keeps its OFFSET (such a file means "no translation beyond the offset"; replacing would
//   collapse the bone), and Take::notes says which joints were read so.
//   rotation = R(c1) * R(c2) * R(c3) for rotation channels listed c1 c2 c3 (intrinsic Euler
//     angles in degrees, in file order; position channels in between are ignored for the order).
// End Sites become joints "<parent>_end" (suffixed _2, _3... when a parent has several) with no
// channels and the End Site OFFSET as their constant translation.

constexpr int kMaxChannelsPerJoint = 6;
constexpr int kMaxJoints = 1000;                             // joints including End Sites
constexpr std::int64_t kMaxValues = std::int64_t(1) << 27;   // frames * channels
constexpr std::int64_t kMaxSamples = std::int64_t(1) << 24;  // frames * joints (~1 GiB of poses)
constexpr double kMaxAbsValue = 1e9;    // larger numbers are corrupt data, not motion
constexpr double kMinFrameTime = 1e-4;  // seconds; validate_take allows at most 10000 fps
// Heights above this many units are taken as centimetres (see choose_unit_scale).
constexpr double kCentimetreThreshold = 10.0;

// ---------------------------------------------------------------------------------------------
// [SECTION] Tokenizer
// ---------------------------------------------------------------------------------------------

struct Token {
  std::string_view text;  // empty at end of input
  std::int64_t line = 0;  // 1-based
  bool end() const { return text.empty(); }
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// Splits the text into whitespace-separated tokens; '{' and '}' are always tokens of their own.
// Lines end at "\n", "\r\n" or a lone "\r".
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
  }

  // The next token, skipping any whitespace and line ends.
  Token next() {
    skip_space(/*cross_lines=*/true);
    return take_token();
  }

  // The next token if it is on the current line; else an end token (and nothing is consumed
  // beyond the whitespace before the line end).
  Token next_on_line() {
    skip_space(/*cross_lines=*/false);
    if (pos_ < text_.size() && (text_[pos_] == '\n' || text_[pos_] == '\r'))
      return Token{{}, line_};
    return take_token();
  }

  Token peek() {
    const std::size_t pos = pos_;
    const std::int64_t line = line_;
    const std::int64_t last = last_line_;
    const Token t = next();
    pos_ = pos;
    line_ = line;
    last_line_ = last;
    return t;
  }

  // Line of the last token read (the line to name when the input ends too early).
  std::int64_t last_line() const { return last_line_; }
  std::size_t remaining_bytes() const { return text_.size() - pos_; }

 private:
  void skip_space(bool cross_lines) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n' || (c == '\r' && (pos_ + 1 >= text_.size() || text_[pos_ + 1] != '\n'))) {
        if (!cross_lines) return;
        ++line_;
      } else if (c == '\r') {
        if (!cross_lines) return;  // the "\r" of "\r\n": the line ends here
      } else if (!is_space(c)) {
        return;
      }
      ++pos_;
    }
  }

  Token take_token() {
    if (pos_ >= text_.size()) return Token{{}, last_line_};
    const std::size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '{' &&
             text_[pos_] != '}') {
        ++pos_;
      }
    }
    last_line_ = line_;
    return Token{text_.substr(start, pos_ - start), line_};
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  std::int64_t last_line_ = 1;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    char y = b[i];
    if (x >= 'a' && x <= 'z') x = static_cast<char>(x - 'a' + 'A');
    if (y >= 'a' && y <= 'z') y = static_cast<char>(y - 'a' + 'A');
    if (x != y) return false;
  }
  return true;
}

// A token as it may be shown in a one-line message: quoted, unprintable bytes as \xNN, long
// tokens cut.
std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (token.size() > kMaxShown) out += "...";
  return out + "'";
}

std::string found(const Token& t) {
  return t.end() ? "the end of the file" : quoted(t.text);
}

std::string format_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] Numbers
// ---------------------------------------------------------------------------------------------

enum class NumberStatus { kOk, kBad, kNonFinite, kTooLarge };

// Locale-independent decimal or scientific notation ("-1.5", "+2", "3e-05"); the whole token
// must be the number.
NumberStatus parse_double(std::string_view s, double& out) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return NumberStatus::kBad;  // "+-1"
  }
  const std::from_chars_result r = std::from_chars(first, last, out);
  if (r.ptr != last) return NumberStatus::kBad;
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow (1e-400) is a harmless zero; overflow is corrupt data.
    bool tiny = false;
    for (const char* p = first; p != last; ++p) {
      if (*p == 'e' || *p == 'E') tiny = p + 1 != last && p[1] == '-';
    }
    if (!tiny) return NumberStatus::kTooLarge;
    out = 0.0;
    return NumberStatus::kOk;
  }
  if (r.ec != std::errc()) return NumberStatus::kBad;
  if (!std::isfinite(out)) return NumberStatus::kNonFinite;
  if (std::fabs(out) > kMaxAbsValue) return NumberStatus::kTooLarge;
  return NumberStatus::kOk;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& path) : lex_(text), path_(path) {}

  Take parse();

 private:
  struct BvhJoint {
    std::string name;
    int parent = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units
    std::vector<Channel> channels;
    int first_value = 0;  // index of its first channel in a frame row
    std::int64_t line = 0;
    bool end_site = false;
  };

  [[noreturn]] void fail(std::int64_t line, const std::string& message) const {
    throw InputError::at_line(path_, line, message);
  }

  double number(const Token& t, const char* what) const;
  [[noreturn]] void value_error(const Token& t, NumberStatus status, std::int64_t frame,
                                int index) const;
  std::int64_t whole_number(const Token& t, const char* what) const;

  void parse_hierarchy();
  void parse_joint_header(const Token& keyword, int parent);
  void parse_offset(BvhJoint& joint);
  void parse_channels(BvhJoint& joint, const Token& keyword);
  std::string end_site_name(int parent) const;

  double choose_unit_scale(std::string& note) const;
  void parse_motion(Take& take, double scale);

  Lexer lex_;
  const std::string& path_;
  std::vector<BvhJoint> joints_;
  int value_count_ = 0;  // channels of all joints: values per frame row
};

double Parser::number(const Token& t, const char* what) const {
  double v = 0.0;
  switch (parse_double(t.text, v)) {
    case NumberStatus::kOk:
      return v;
    case NumberStatus::kBad:
      fail(t.line, std::string("expected a number for ") + what + ", found " + found(t));
    case NumberStatus::kNonFinite:
      fail(t.line, std::string("expected a finite number for ") + what + ", found " + found(t));
    case NumberStatus::kTooLarge:
      fail(t.line, std::string("number ") + quoted(t.text) + " for " + what +
                       " is out of range (|value| <= " + format_double(kMaxAbsValue) + ")");
  }
  return v;
}

// A bad channel value: names the frame (1-based), the value's place in the row, its joint and
// channel.
void Parser::value_error(const Token& t, NumberStatus status, std::int64_t frame, int index) const {
  std::string where =
      "value " + std::to_string(index + 1) + " of frame " + std::to_string(frame + 1);
  for (const BvhJoint& joint : joints_) {
    const int c = index - joint.first_value;
    if (c >= 0 && c < static_cast<int>(joint.channels.size())) {
      where += " (" + std::string(channel_name(joint.channels[static_cast<std::size_t>(c)])) +
               " of '" + joint.name + "')";
    }
  }
  switch (status) {
    case NumberStatus::kNonFinite:
      fail(t.line, "expected a finite number for " + where + ", found " + found(t));
    case NumberStatus::kTooLarge:
      fail(t.line, "number " + quoted(t.text) + " for " + where +
                       " is out of range (|value| <= " + format_double(kMaxAbsValue) + ")");
    case NumberStatus::kOk:
    case NumberStatus::kBad:
      break;
  }
  fail(t.line, "expected a number for " + where + ", found " + found(t));
}

std::int64_t Parser::whole_number(const Token& t, const char* what) const {
  std::int64_t v = 0;
  const char* last = t.text.data() + t.text.size();
  const std::from_chars_result r = std::from_chars(t.text.data(), last, v);
  if (t.end() || r.ptr != last || r.ec != std::errc()) {
    fail(t.line, std::string("expected a whole number for ") + what + ", found " + found(t));
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] Hierarchy
// ---------------------------------------------------------------------------------------------

void Parser::parse_hierarchy() {
  const Token first = lex_.next();
  if (first.end()) fail(1, "empty file: expected a BVH file starting with 'HIERARCHY'");
  if (!iequals(first.text, "HIERARCHY")) {
    fail(first.line, "expected 'HIERARCHY' at the start of a BVH file, found " + found(first));
  }
  // Open joints, innermost last: index into joints_ and the line of its '{'.
  std::vector<std::pair<int, std::int64_t>> open;
  std::vector<bool> has_offset;
  std::vector<bool> has_channels;
  while (true) {
    const Token t = lex_.next();
    if (open.empty()) {
      if (iequals(t.text, "ROOT")) {
        parse_joint_header(t, -1);
      } else if (iequals(t.text, "MOTION")) {
        if (joints_.empty()) fail(t.line, "found 'MOTION' before any ROOT joint");
        break;
      } else if (t.end()) {
        fail(t.line, joints_.empty() ? "the file ends after 'HIERARCHY': expected 'ROOT'"
                                     : "the file ends after the hierarchy: expected 'MOTION'");
      } else if (t.text == "}") {
        fail(t.line, "unbalanced braces: '}' without a matching '{'");
      } else {
        fail(t.line, std::string("expected 'ROOT' or 'MOTION'") +
                         (joints_.empty() ? " after 'HIERARCHY'" : " after a joint's '}'") +
                         ", found " + found(t));
      }
    } else {
      const int j = open.back().first;
      BvhJoint& joint = joints_[static_cast<std::size_t>(j)];
      if (t.end()) {
        fail(t.line, "the file ends inside " +
                         std::string(joint.end_site ? "the End Site of '" : "joint '") +
                         joint.name + "' (opened on line " + std::to_string(open.back().second) +
                         "): expected '}'");
      } else if (iequals(t.text, "OFFSET")) {
        if (has_offset[static_cast<std::size_t>(j)])
          fail(t.line, "second OFFSET in joint '" + joint.name + "'");
        parse_offset(joint);
        has_offset[static_cast<std::size_t>(j)] = true;
        continue;
      } else if (iequals(t.text, "CHANNELS")) {
        if (joint.end_site) fail(t.line, "an End Site has no CHANNELS (in '" + joint.name + "')");
        if (has_channels[static_cast<std::size_t>(j)]) {
          fail(t.line, "second CHANNELS in joint '" + joint.name + "'");
        }
        parse_channels(joint, t);
        has_channels[static_cast<std::size_t>(j)] = true;
        continue;
      } else if (iequals(t.text, "JOINT") || iequals(t.text, "End")) {
        if (joint.end_site) fail(t.line, "an End Site cannot have children, found " + found(t));
        if (!has_offset[static_cast<std::size_t>(j)]) {
          fail(t.line, "expected OFFSET in joint '" + joint.name + "' before its children, found " +
                           found(t));
        }
        parse_joint_header(t, j);
      } else if (t.text == "}") {
        if (!has_offset[static_cast<std::size_t>(j)]) {
          fail(t.line, "joint '" + joint.name + "' closes without an OFFSET");
        }
        open.pop_back();
        continue;
      } else if (iequals(t.text, "ROOT")) {
        fail(t.line, "'ROOT' inside joint '" + joint.name + "' (opened on line " +
                         std::to_string(open.back().second) + "): expected '}' first");
      } else {
        fail(t.line, "unknown keyword " + found(t) + " in joint '" + joint.name +
                         "': expected OFFSET, CHANNELS, JOINT, End Site or '}'");
      }
    }
    // A joint header was read: its '{' follows.
    const Token brace = lex_.next();
    if (brace.text != "{") {
      const BvhJoint& opened = joints_.back();
      fail(brace.line, "expected '{' after " +
                           (opened.end_site ? std::string("'End Site'") : "'" + opened.name + "'") +
                           ", found " + found(brace));
    }
    open.emplace_back(static_cast<int>(joints_.size()) - 1, brace.line);
    has_offset.push_back(false);
    has_channels.push_back(false);
  }
  if (value_count_ == 0)
    fail(lex_.last_line(), "no joint has CHANNELS: there is no motion to read");
}

// Reads the name after ROOT / JOINT / End Site and appends the joint.
void Parser::parse_joint_header(const Token& keyword, int parent) {
  if (joints_.size() >= static_cast<std::size_t>(kMaxJoints)) {
    fail(keyword.line, "more than " + std::to_string(kMaxJoints) + " joints (End Sites included)");
  }
  BvhJoint joint;
  joint.parent = parent;
  joint.line = keyword.line;
  if (iequals(keyword.text, "End")) {
    const Token site = lex_.next_on_line();
    if (!iequals(site.text, "Site"))
      fail(keyword.line, "expected 'End Site', found 'End' " + found(site));
    joint.end_site = true;
    joint.name = end_site_name(parent);
  } else {
    // The name is the rest of the line up to an optional '{' (names with spaces are kept).
    while (lex_.peek().line == keyword.line && !lex_.peek().end() && lex_.peek().text != "{") {
      const Token part = lex_.next();
      if (!joint.name.empty()) joint.name += ' ';
      joint.name.append(part.text.data(), part.text.size());
    }
    if (joint.name.empty()) {
      fail(keyword.line, "expected a joint name after " + quoted(keyword.text));
    }
    for (const BvhJoint& other : joints_) {
      if (other.name == joint.name) {
        fail(keyword.line, "joint name '" + joint.name + "' is used twice (first on line " +
                               std::to_string(other.line) + ")");
      }
    }
  }
  joints_.push_back(std::move(joint));
}

std::string Parser::end_site_name(int parent) const {
  const std::string base = joints_[static_cast<std::size_t>(parent)].name + "_end";
  std::string name = base;
  for (int k = 2;; ++k) {
    bool taken = false;
    for (const BvhJoint& other : joints_) taken = taken || other.name == name;
    if (!taken) return name;
    name = base + "_" + std::to_string(k);
  }
}

void Parser::parse_offset(BvhJoint& joint) {
  for (int axis = 0; axis < 3; ++axis) {
    const Token t = lex_.next();
    joint.offset[axis] = number(t, "an OFFSET component (3 expected)");
  }
}

void Parser::parse_channels(BvhJoint& joint, const Token& keyword) {
  const Token count_token = lex_.next();
  const std::int64_t count = whole_number(count_token, "the CHANNELS count");
  if (count < 0 || count > kMaxChannelsPerJoint) {
    fail(count_token.line, "CHANNELS " + std::to_string(count) + " in joint '" + joint.name +
                               "': a joint has 0 to " + std::to_string(kMaxChannelsPerJoint) +
                               " channels");
  }
  static constexpr std::array<std::pair<const char*, Channel>, 6> kNames = {
      {{"Xposition", Channel::kXposition},
       {"Yposition", Channel::kYposition},
       {"Zposition", Channel::kZposition},
       {"Xrotation", Channel::kXrotation},
       {"Yrotation", Channel::kYrotation},
       {"Zrotation", Channel::kZrotation}}};
  joint.first_value = value_count_;
  for (std::int64_t i = 0; i < count; ++i) {
    const Token t = lex_.next();
    bool known = false;
    for (const auto& [name, channel] : kNames) {
      if (!iequals(t.text, name)) continue;
      if (std::find(joint.channels.begin(), joint.channels.end(), channel) !=
          joint.channels.end()) {
        fail(t.line,
             std::string("channel ") + name + " is listed twice in joint '" + joint.name + "'");
      }
      joint.channels.push_back(channel);
      known = true;
    }
    if (!known) {
      fail(t.line, "expected a channel name (Xposition ... Zrotation) for CHANNELS " +
                       std::to_string(count) + " of joint '" + joint.name + "' (line " +
                       std::to_string(keyword.line) + "), found " + found(t));
    }
  }
  value_count_ += static_cast<int>(count);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] Units
// ---------------------------------------------------------------------------------------------
//
// A BVH file does not state its unit. Rule: the rest skeleton's extent along its most spread
// axis (max - min of the rest joint positions, End Sites included, offsets summed without any
// rotation) above 10 units means centimetres (scale 0.01); otherwise metres (scale 1). A person
// is 1-2 m tall, i.e. 100-200 cm; inches (~70) are read as centimetres, millimetres (~1700) as
// 17 m: such files need converting first.
double Parser::choose_unit_scale(std::string& note) const {
  std::vector<Eigen::Vector3d> rest(joints_.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const int parent = joints_[j].parent;
    rest[j] = joints_[j].offset +
              (parent < 0 ? Eigen::Vector3d::Zero() : rest[static_cast<std::size_t>(parent)]);
    lo = lo.cwiseMin(rest[j]);
    hi = hi.cwiseMax(rest[j]);
  }
  Eigen::Index axis = 0;
  const double extent = (hi - lo).maxCoeff(&axis);
  const std::string where = "the rest skeleton spans " + format_double(extent) + " units along " +
                            static_cast<char>('X' + axis);
  if (extent > kCentimetreThreshold) {
    note = "BVH lengths assumed in centimetres and scaled by 0.01 to metres (" + where +
           ", more than 10)";
    return 0.01;
  }
  note = "BVH lengths assumed in metres (" + where + ", at most 10)";
  return 1.0;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] Motion
// ---------------------------------------------------------------------------------------------

void Parser::parse_motion(Take& take, double scale) {
  // "Frames: N" (also "Frames:N").
  Token t = lex_.next();
  const std::int64_t frames_line = t.line;
  std::int64_t frames = 0;
  {
    if (iequals(t.text, "Frames:")) {
      const Token n = lex_.next_on_line();
      if (n.end()) fail(t.line, "expected the frame count after 'Frames:'");
      frames = whole_number(n, "'Frames:'");
    } else if (t.text.size() > 7 && iequals(t.text.substr(0, 7), "Frames:")) {
      frames = whole_number(Token{t.text.substr(7), t.line}, "'Frames:'");
    } else {
      fail(t.line, "expected 'Frames:' after 'MOTION', found " + found(t));
    }
  }
  if (frames < 1)
    fail(frames_line, "'Frames: " + std::to_string(frames) + "': a take needs at least one frame");
  const std::int64_t joint_count = static_cast<std::int64_t>(joints_.size());
  if (frames > kMaxValues / value_count_ || frames > kMaxSamples / joint_count) {
    fail(frames_line, "'Frames: " + std::to_string(frames) + "' with " +
                          std::to_string(value_count_) + " channels and " +
                          std::to_string(joint_count) +
                          " joints is too large (at most 2^27 values and 2^24 joint samples)");
  }

  // "Frame Time: SECONDS" (also "Frame Time:SECONDS").
  t = lex_.next();
  if (!iequals(t.text, "Frame"))
    fail(t.line, "expected 'Frame Time:' after 'Frames:', found " + found(t));
  const Token time_word = lex_.next_on_line();
  Token time_value;
  if (iequals(time_word.text, "Time:")) {
    time_value = lex_.next_on_line();
    if (time_value.end())
      fail(t.line, "expected the frame duration in seconds after 'Frame Time:'");
  } else if (time_word.text.size() > 5 && iequals(time_word.text.substr(0, 5), "Time:")) {
    time_value = Token{time_word.text.substr(5), time_word.line};
  } else {
    fail(t.line, "expected 'Frame Time:' after 'Frames:', found 'Frame' " + found(time_word));
  }
  const double frame_time = number(time_value, "'Frame Time:' (seconds)");
  if (!(frame_time >= kMinFrameTime)) {
    fail(time_value.line, "'Frame Time: " + std::string(time_value.text) +
                              "' must be at least 0.0001 seconds (at most 10000 fps)");
  }
  // Exporters print the frame time rounded (0.03333334): snap to a whole rate within 1e-4.
  take.fps = 1.0 / frame_time;
  const double whole = std::round(take.fps);
  if (whole >= 1.0 && std::fabs(take.fps - whole) <= 1e-4 * whole) take.fps = whole;

  // Each row: value_count_ numbers on one line. Memory grows with the rows actually present,
  // never with the header's claim alone (each value takes at least 2 bytes of text).
  const std::size_t n = joints_.size();
  const std::int64_t room =
      static_cast<std::int64_t>(lex_.remaining_bytes()) / (2 * value_count_) + 1;
  take.local.reserve(static_cast<std::size_t>(std::min(frames, room)) * n);
  std::vector<double> row(static_cast<std::size_t>(value_count_));
  // Per joint: has position channels; some position value is not 0 (see the fallback above).
  std::vector<char> has_position(n, 0);
  std::vector<char> moved(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    for (const Channel c : joints_[j].channels) {
      has_position[j] = has_position[j] || c == Channel::kXposition ||
                        c == Channel::kYposition || c == Channel::kZposition;
    }
  }
  std::int64_t rows = 0;
  std::int64_t last_row_line = time_value.line;
  while (true) {
    Token v = lex_.next();
    if (v.end()) break;
    const std::int64_t line = v.line;
    if (rows == frames) {
      // Count the rest so the message says how many rows there are.
      std::int64_t total = rows + 1;
      std::int64_t previous = line;
      for (Token u = lex_.next(); !u.end(); u = lex_.next()) {
        if (u.line != previous) ++total;
        previous = u.line;
      }
      fail(line, "data row " + std::to_string(frames + 1) + " found but 'Frames:' on line " +
                     std::to_string(frames_line) + " says " + std::to_string(frames) +
                     " frames (the file has " + std::to_string(total) + " data rows)");
    }
    int count = 0;
    for (; !v.end(); v = lex_.next_on_line()) {
      if (count < value_count_) {
        double& value = row[static_cast<std::size_t>(count)];
        const NumberStatus status = parse_double(v.text, value);
        if (status != NumberStatus::kOk) value_error(v, status, rows, count);
      }
      ++count;
    }
    if (count != value_count_) {
      fail(line, "frame " + std::to_string(rows + 1) + " has " + std::to_string(count) +
                     " values, expected " + std::to_string(value_count_) + " (one per channel)");
    }
    for (std::size_t j = 0; j < n; ++j) {
      const BvhJoint& joint = joints_[j];
      LocalTransform local;
      Eigen::Vector3d position =
          has_position[j] ? Eigen::Vector3d::Zero() : Eigen::Vector3d(joint.offset);
      Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const double value = row[static_cast<std::size_t>(joint.first_value) + c];
        constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;
        switch (joint.channels[c]) {
          case Channel::kXposition:
            position.x() = value;
            moved[j] = moved[j] || value != 0.0;
            break;
          case Channel::kYposition:
            position.y() = value;
            moved[j] = moved[j] || value != 0.0;
            break;
          case Channel::kZposition:
            position.z() = value;
            moved[j] = moved[j] || value != 0.0;
            break;
          case Channel::kXrotation:
            rotation =
                rotation * Eigen::AngleAxisd(value * kRadiansPerDegree, Eigen::Vector3d::UnitX());
            break;
          case Channel::kYrotation:
            rotation =
                rotation * Eigen::AngleAxisd(value * kRadiansPerDegree, Eigen::Vector3d::UnitY());
            break;
          case Channel::kZrotation:
            rotation =
                rotation * Eigen::AngleAxisd(value * kRadiansPerDegree, Eigen::Vector3d::UnitZ());
            break;
        }
      }
      local.translation = position * scale;
      local.rotation = rotation.normalized();
      take.local.push_back(local);
    }
    ++rows;
    last_row_line = line;
  }
  if (rows != frames) {
    fail(frames_line, "'Frames:' says " + std::to_string(frames) + " frames but only " +
                          std::to_string(rows) + " data rows follow" +
                          (rows > 0 ? " (the last on line " + std::to_string(last_row_line) + ")"
                                    : std::string()));
  }
  take.frame_count = static_cast<int>(frames);

  // Fallback: non-root position channels that are 0 throughout while the OFFSET is not.
  std::string kept;
  int kept_count = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = joints_[j];
    if (joint.parent < 0 || !has_position[j] || moved[j] || joint.offset.isZero(0.0)) continue;
    for (std::int64_t f = 0; f < frames; ++f) {
      take.local[static_cast<std::size_t>(f) * n + j].translation = joint.offset * scale;
    }
    if (kept_count < 5) kept += (kept.empty() ? "'" : ", '") + joint.name + "'";
    ++kept_count;
  }
  if (kept_count > 0) {
    take.notes.push_back(
        "BVH position channels of " + std::to_string(kept_count) + " non-root joint(s) (" + kept +
        (kept_count > 5 ? ", ..." : "") +
        ") are 0 on every frame while their OFFSET is not: their OFFSET is kept as the "
        "translation (position channels otherwise replace the OFFSET)");
  }
}

Take Parser::parse() {
  parse_hierarchy();
  Take take;
  take.source = path_;
  take.format = TakeFormat::kBvh;
  std::string note;
  const double scale = choose_unit_scale(note);
  take.notes.push_back(note);
  take.skeleton.joints.reserve(joints_.size());
  for (const BvhJoint& j : joints_) {
    Joint joint;
    joint.name = j.name;
    joint.parent = j.parent;
    joint.rest_translation = j.offset * scale;
    joint.channels = j.channels;
    take.skeleton.joints.push_back(std::move(joint));
  }
  parse_motion(take, scale);
  return take;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// [SECTION] Entry points
// ---------------------------------------------------------------------------------------------

Take parse_bvh(std::string_view text, const std::string& path) {
  Take take = Parser(text, path).parse();
  validate_take(take);
  return take;
}

Take load_bvh(const std::string& path) {
  return parse_bvh(read_file_bytes(path), path);
}

}  // namespace labanseg
