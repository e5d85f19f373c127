// C3D reader: the real HDM05 take (44 markers, float, Intel, 120 fps), DEC and MIPS variants
// converted from it, malformed files made from its bytes, and synthetic files with known
// answers (int16 storage, analog samples, units, LABELS2, up-axis rules, gaps).
#include "labanseg/authoring/io/c3d_loader.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "c3d_writer.h"
#include "take_compare.h"
#include "test_data.h"

using namespace labanseg;
using namespace labanseg::test;

namespace {

// Where one parameter of an Intel-order file lives.
struct ParamAt {
  std::size_t record = 0;  // first byte of the record
  std::size_t type = 0;    // the element-size byte
  std::size_t data = 0;    // first data byte
  int element = 0;         // -1, 1, 2, 4
  std::size_t count = 0;   // elements
};

// Walks the parameter section of an Intel-order file: "GROUP:NAME" -> where it is.
// `offset_fields` (optional) receives the position of every record's next-record offset.
std::map<std::string, ParamAt> parameter_map(const std::string& b,
                                             std::vector<std::size_t>* offset_fields = nullptr) {
  std::map<std::string, ParamAt> out;
  std::map<int, std::string> groups;
  std::vector<std::pair<int, std::pair<std::string, ParamAt>>> params;
  std::size_t at = (static_cast<std::uint8_t>(b[0]) - 1u) * 512 + 4;
  while (true) {
    const int name_length = std::abs(static_cast<std::int8_t>(b[at]));
    const int group = static_cast<std::int8_t>(b[at + 1]);
    if (name_length == 0) break;
    const std::string name = b.substr(at + 2, static_cast<std::size_t>(name_length));
    const std::size_t offset_at = at + 2 + static_cast<std::size_t>(name_length);
    const auto offset = static_cast<std::int16_t>(get_u16(b, offset_at));
    if (offset_fields) offset_fields->push_back(offset_at);
    if (group < 0) {
      groups[-group] = name;
    } else {
      ParamAt p;
      p.record = at;
      p.type = offset_at + 2;
      p.element = static_cast<std::int8_t>(b[p.type]);
      const std::size_t dims = static_cast<std::uint8_t>(b[p.type + 1]);
      p.count = 1;
      for (std::size_t d = 0; d < dims; ++d)
        p.count *= static_cast<std::uint8_t>(b[p.type + 2 + d]);
      p.data = p.type + 2 + dims;
      params.push_back({group, {name, p}});
    }
    if (offset == 0) break;
    at = offset_at + static_cast<std::size_t>(offset);
  }
  for (const auto& [group, entry] : params) out[groups[group] + ":" + entry.first] = entry.second;
  return out;
}

// IEEE single (little-endian bytes at `at`) rewritten in place as a DEC F-float: exponent + 2,
// the two 16-bit words swapped.
void ieee_to_dec(std::string& b, std::size_t at) {
  std::uint32_t u;
  const float v = get_f32(b, at);
  std::memcpy(&u, &v, 4);
  std::uint32_t exponent = (u >> 23) & 0xFF;
  std::uint16_t high = 0, low = 0;
  if (exponent != 0) {
    REQUIRE(exponent + 2 <= 255);
    exponent += 2;
    high = static_cast<std::uint16_t>(((u >> 31) << 15) | (exponent << 7) | ((u >> 16) & 0x7F));
    low = static_cast<std::uint16_t>(u & 0xFFFF);
  }
  put_u16(b, at, high);
  put_u16(b, at + 2, low);
}
void swap16(std::string& b, std::size_t at) {
  std::swap(b[at], b[at + 1]);
}
void swap32(std::string& b, std::size_t at) {
  std::swap(b[at], b[at + 3]);
  std::swap(b[at + 1], b[at + 2]);
}

enum class Target { kDec, kMips };

// Converts an Intel file to DEC (floats only) or MIPS (every number big-endian): the
// header's numbers, every parameter record, and the whole data section.
std::string convert(std::string b, Target target) {
  const auto num16 = [&](std::size_t at) {
    if (target == Target::kMips) swap16(b, at);
  };
  const auto num32 = [&](std::size_t at) {
    if (target == Target::kMips)
      swap32(b, at);
    else
      ieee_to_dec(b, at);
  };
  const bool float_storage = get_f32(b, 12) < 0;
  const std::size_t points = get_u16(b, 2), analog = get_u16(b, 4);
  const std::size_t frames = std::size_t(get_u16(b, 8)) - get_u16(b, 6) + 1;
  const std::size_t data = (std::size_t(get_u16(b, 16)) - 1) * 512;
  std::vector<std::size_t> offset_fields;
  const std::map<std::string, ParamAt> params = parameter_map(b, &offset_fields);  // Intel order
  for (std::size_t word : {2, 3, 4, 5, 6, 9, 10}) num16(2 * (word - 1));
  num32(12);
  num32(20);
  for (std::size_t at : offset_fields) num16(at);
  for (const auto& [name, p] : params) {
    for (std::size_t k = 0; k < p.count; ++k) {
      if (p.element == 2) num16(p.data + 2 * k);
      if (p.element == 4) num32(p.data + 4 * k);
    }
  }
  const std::size_t values = frames * (4 * points + analog);
  for (std::size_t k = 0; k < values; ++k) {
    if (float_storage)
      num32(data + 4 * k);
    else
      num16(data + 2 * k);
  }
  b[(static_cast<std::uint8_t>(b[0]) - 1u) * 512 + 3] =
      static_cast<char>(target == Target::kDec ? 85 : 86);
  return b;
}

// ---------------------------------------------------------------------------------------

std::string hdm05_c3d_path() {
  return test::data_path("hdm05/HDM_dg_06-03_03_120.c3d");
}

// Expects parse_c3d to throw a one-line "PATH: byte N: ..." error containing `text`.
void expect_byte_error(const std::string& bytes, const std::string& text, std::uint64_t byte) {
  try {
    parse_c3d(bytes, "bad.c3d");
    FAIL("expected an InputError containing: " << text);
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what.rfind("bad.c3d: byte " + std::to_string(byte) + ": ", 0) == 0);
    CHECK(what.find(text) != std::string::npos);
  }
}

int index_of(const Take& take, const std::string& name) {
  const int j = take.skeleton.find(name);
  REQUIRE_MESSAGE(j >= 0, "no marker " << name);
  return j;
}

// Position of marker `j` on frame `f` in the file's raw float data (HDM05: float storage).
Eigen::Vector3d raw_hdm05(const std::string& b, int f, int j) {
  const std::size_t at =
      9 * 512 + (static_cast<std::size_t>(f) * 44 + static_cast<std::size_t>(j)) * 16;
  return Eigen::Vector3d(get_f32(b, at), get_f32(b, at + 4), get_f32(b, at + 8));
}

}  // namespace

TEST_CASE("C3D: the HDM05 take reads as 44 named markers at 120 fps, in metres, Y up") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string bytes = read_file_bytes(hdm05_c3d_path());
  const Take take = load_c3d(hdm05_c3d_path());
  CHECK(take.format == TakeFormat::kC3d);
  CHECK(take.skeleton.joint_count() == 44);
  CHECK(take.frame_count == 202);  // header frames 2925..3126
  CHECK(take.fps == doctest::Approx(120.0));
  CHECK(take.skeleton.joints[0].name == "*0");
  CHECK(take.skeleton.joints[3].name == "Daniel:LFHD");  // prefix kept, trailing spaces gone
  CHECK(take.skeleton.joints[43].name == "Daniel:RMT5");
  CHECK(take.gaps.empty());
  CHECK(take.present.size() == 44u * 202u);
  for (const Joint& j : take.skeleton.joints) CHECK(j.parent == -1);

  // Lab frame is Z-up in millimetres: (x, y, z) mm -> (x, z, -y) / 1000 m.
  for (int f : {0, 101, 201}) {
    for (int j : {3, 16, 40}) {
      const Eigen::Vector3d raw = raw_hdm05(bytes, f, j);
      const Eigen::Vector3d& p = take.local_at(f, j).translation;
      CHECK(p.x() == doctest::Approx(raw.x() / 1000.0));
      CHECK(p.y() == doctest::Approx(raw.z() / 1000.0));
      CHECK(p.z() == doctest::Approx(-raw.y() / 1000.0));
    }
  }
  // Frame 1 of the file: LFHD at (1279, 1088, 1755) mm in the lab.
  CHECK(take.local_at(0, 3).translation.y() == doctest::Approx(1.755).epsilon(0.001));

  // A person: the head markers sit well above the ankles and the toes near the floor.
  const int lfhd = index_of(take, "Daniel:LFHD"), lank = index_of(take, "Daniel:LANK");
  const int rank = index_of(take, "Daniel:RANK"), ltoe = index_of(take, "Daniel:LTOE");
  double min_height = 1e9, max_height = 0, min_toe = 1e9;
  for (int f = 0; f < take.frame_count; ++f) {
    const double ankle =
        std::min(take.local_at(f, lank).translation.y(), take.local_at(f, rank).translation.y());
    const double h = take.local_at(f, lfhd).translation.y() - ankle;
    min_height = std::min(min_height, h);
    max_height = std::max(max_height, h);
    min_toe = std::min(min_toe, take.local_at(f, ltoe).translation.y());
  }
  MESSAGE("HDM05 head-over-lowest-ankle height: " << min_height << " .. " << max_height << " m");
  CHECK(min_height > 1.5);  // measured 1.545 .. 1.634 m
  CHECK(max_height < 1.7);
  CHECK(min_toe > -0.05);
  CHECK(min_toe < 0.15);

  bool told_up = false;
  for (const std::string& n : take.notes)
    told_up |= n.find("up axis +Z from the head markers") != std::string::npos;
  CHECK(told_up);
  CHECK(take_roles(take).has_required());
}

TEST_CASE("C3D: DEC and MIPS variants of the HDM05 take read back to the same values") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string intel = read_file_bytes(hdm05_c3d_path());
  const Take reference = parse_c3d(intel, "intel.c3d");
  for (Target target : {Target::kDec, Target::kMips}) {
    const std::string bytes = convert(intel, target);
    CAPTURE(static_cast<int>(target));
    REQUIRE(bytes != intel);
    if (target == Target::kDec) {
      // Frame rate 120.0: IEEE 0x42F00000 (exponent 133); as a DEC F-float exponent 135,
      // the sign/exponent word first: 0x43F0, 0x0000 = (0.5 + 0.4375) * 2^(135 - 128).
      CHECK(get_u16(intel, 22) == 0x42F0);
      CHECK(get_u16(bytes, 20) == 0x43F0);
      CHECK(get_u16(bytes, 22) == 0x0000);
    }
    const Take take = parse_c3d(bytes, "converted.c3d");
    REQUIRE(take.skeleton.joint_count() == 44);
    REQUIRE(take.frame_count == 202);
    CHECK(take.fps == 120.0);
    for (int j = 0; j < 44; ++j)
      CHECK(take.skeleton.joints[j].name == reference.skeleton.joints[j].name);
    bool same = true;
    for (std::size_t i = 0; i < take.local.size(); ++i) {
      same &= take.local[i].translation == reference.local[i].translation;
    }
    CHECK(same);
    bool named = false;
    for (const std::string& n : take.notes) {
      named |=
          n.find(target == Target::kDec ? "DEC processor" : "MIPS processor") != std::string::npos;
    }
    CHECK(named);
  }
}

TEST_CASE("C3D: malformed files give one-line errors with a byte offset") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string good = read_file_bytes(hdm05_c3d_path());
  const std::map<std::string, ParamAt> params = parameter_map(good);
  REQUIRE(params.count("POINT:USED"));
  REQUIRE(params.count("POINT:LABELS"));
  REQUIRE(params.count("TRIAL:ACTUAL_END_FIELD"));

  expect_byte_error(good.substr(0, 300), "shorter than the 512-byte C3D header", 300);
  expect_byte_error("", "shorter than the 512-byte C3D header", 0);
  {
    std::string b = good;
    b[1] = 0x51;
    expect_byte_error(b, "expected the C3D key byte 0x50, found 0x51", 1);
  }
  {
    std::string b = good.substr(0, 4096);
    b[0] = static_cast<char>(200);
    expect_byte_error(b, "past the end of the file (4096 bytes)", 0);
  }
  {
    std::string b = good;
    b[512 + 3] = 99;
    expect_byte_error(b, "unknown processor type 99 (expected 84 Intel, 85 DEC or 86 MIPS)", 515);
  }
  // Not one whole frame: 44 markers x 16 bytes from byte 4608, 700 bytes present.
  expect_byte_error(good.substr(0, 4608 + 700), "should hold 142208 bytes", 4608);
  expect_byte_error(good.substr(0, 4608 + 700), "(202 frames x 44 markers, float)", 4608);
  expect_byte_error(good.substr(0, 4608 + 700), "but 700 bytes are present", 4608);
  {
    std::string b = good;  // header and POINT:USED agree on a count this reader refuses
    put_u16(b, params.at("POINT:USED").data, 20000);
    put_u16(b, 2, 20000);
    expect_byte_error(b, "claims 20000 markers, more than the 10000",
                      params.at("POINT:USED").record);
  }
  {
    std::string b = good;  // POINT:LABELS claims 255 x 255 characters
    const ParamAt& labels = params.at("POINT:LABELS");
    b[labels.data - 2] = static_cast<char>(255);
    b[labels.data - 1] = static_cast<char>(255);
    expect_byte_error(
        b, "parameter 'LABELS' data (65025 bytes) runs past the end of the parameter section",
        labels.data);
  }
  {
    std::string b = good;
    b[params.at("POINT:USED").type] = 3;
    expect_byte_error(b, "element size 3", params.at("POINT:USED").type);
  }
  {
    std::string b = good;  // a record pointing backwards
    put_u16(b, params.at("POINT:USED").type - 2, 0xFFF0);
    expect_byte_error(b, "must point forwards", params.at("POINT:USED").type - 2);
  }
  {
    std::string b = good;
    const ParamAt& units = params.at("POINT:UNITS");
    b[units.data] = 'f';
    b[units.data + 1] = 't';
    expect_byte_error(b, "POINT:UNITS is 'ft' (expected mm, cm, m or in)", units.data);
  }
  {
    std::string b = good;  // neither POINT:RATE nor the header holds a usable rate
    put_f32(b, params.at("POINT:RATE").data, -5.0f);
    put_f32(b, 20, -5.0f);
    expect_byte_error(b, "the frame rate is -5", params.at("POINT:RATE").record);
  }
}

TEST_CASE("C3D: HDM05 bytes whose header and parameters disagree read what the data holds") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string good = read_file_bytes(hdm05_c3d_path());
  const Take reference = parse_c3d(good, "hdm05.c3d");
  const std::map<std::string, ParamAt> params = parameter_map(good);
  const auto same_samples = [&](const Take& take, int frames) {
    REQUIRE(take.frame_count == frames);
    REQUIRE(take.skeleton.joint_count() == 44);
    bool same = true;
    for (std::size_t i = 0; i < take.local.size(); ++i) {
      same &= take.local[i].translation == reference.local[i].translation;
    }
    CHECK(same);
  };
  const auto read = [](const std::string& b) {
    const Take take = parse_c3d(b, "changed.c3d");
    for (const std::string& n : take.notes) MESSAGE(n);
    return take;
  };
  SUBCASE("a truncated file reads its whole frames") {
    // 95392 bytes of data from byte 4608: 135 frames of 704 bytes.
    const Take take = read(good.substr(0, 100000));
    same_samples(take, 135);
    CHECK(has_note(take, "the data section holds 135 whole frames, not the 202 claimed by "
                         "POINT:FRAMES and TRIAL:ACTUAL_START_FIELD/END_FIELD (frames 2925-3126) "
                         "and header words 4-5 (frames 2925-3126): reading 135"));
    CHECK(has_note(take, "C3D: 44 markers, float storage, Intel processor, frames 2925-3059"));
  }
  SUBCASE("POINT:USED 60 where the header and the data say 44") {
    std::string b = good;
    put_u16(b, params.at("POINT:USED").data, 60);
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(has_note(take, "markers: POINT:USED says 60, header word 2 says 44; using 44 from header "
                         "word 2, which the data section fits"));
  }
  SUBCASE("TRIAL fields that count 1000 frames more than POINT:FRAMES and the data") {
    std::string b = good;
    put_u16(b, params.at("TRIAL:ACTUAL_END_FIELD").data, 3126 + 1000);
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(has_note(take, "frames: POINT:FRAMES and header words 4-5 (frames 2925-3126) say 202, "
                         "TRIAL:ACTUAL_START_FIELD/END_FIELD (frames 2925-4126) says 1202; using "
                         "202 from POINT:FRAMES and header words 4-5 (frames 2925-3126), which "
                         "the data section fits"));
  }
  SUBCASE("a 32-bit TRIAL end of 2^31 frames") {
    std::string b = good;
    put_u16(b, params.at("TRIAL:ACTUAL_END_FIELD").data + 2, 0x7FFF);
    same_samples(read(b), 202);
  }
  SUBCASE("a header whose last frame comes before its first") {
    std::string b = good;
    put_u16(b, 8, 100);
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(has_note(take, "header words 4-5 (frames 2925-100) says -2824"));
  }
  SUBCASE("a POINT:RATE of -5 where the header says 120") {
    std::string b = good;
    put_f32(b, params.at("POINT:RATE").data, -5.0f);
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(take.fps == 120.0);
    CHECK(has_note(take, "frame rate: POINT:RATE says -5, header words 11-12 says 120; using 120 "
                         "from header words 11-12"));
  }
  SUBCASE("no POINT:LABELS") {
    std::string b = good;
    b[params.at("POINT:LABELS").record + 7] = 'Z';  // "LABELS" -> "LABELZ"
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(take.skeleton.joints[3].name == "*3");
    CHECK(has_note(take, "no POINT:LABELS: the markers are named *0-*43"));
  }
  SUBCASE("40 labels for 44 markers") {
    std::string b = good;
    b[params.at("POINT:LABELS").data - 1] = 40;
    const Take take = read(b);
    same_samples(take, 202);
    CHECK(take.skeleton.joints[39].name == "Daniel:RSHN");
    CHECK(take.skeleton.joints[40].name == "*40");
    CHECK(has_note(take, "POINT:LABELS names 40 of the 44 markers: the others are named *40-*43"));
  }
}

TEST_CASE("C3D: NaN and negative residuals are gaps; short ones interpolated, long ones held") {
  LABANSEG_REQUIRE_SHARED_DATA();
  std::string b = read_file_bytes(hdm05_c3d_path());
  const Take reference = parse_c3d(b, "hdm05.c3d");
  const auto sample = [](int f, int j) {
    return 9 * 512 + (static_cast<std::size_t>(f) * 44 + static_cast<std::size_t>(j)) * 16;
  };
  const int lfhd = 3, strn = 10, lank = 33;
  put_f32(b, sample(10, lfhd), std::numeric_limits<float>::quiet_NaN());   // 1 frame, NaN x
  for (int f = 20; f <= 25; ++f) put_f32(b, sample(f, strn) + 12, -1.0f);  // 6 frames
  for (int f = 50; f <= 80; ++f) put_f32(b, sample(f, lank) + 12, -1.0f);  // 31 frames
  for (int f = 0; f <= 4; ++f) put_f32(b, sample(f, strn) + 12, -1.0f);    // at the start
  const Take take = parse_c3d(b, "gaps.c3d");
  REQUIRE(take.gaps.size() == 4);
  CHECK(take.gaps[0].joint == strn);
  CHECK(take.gaps[0].first == 0);
  CHECK(take.gaps[0].last == 4);
  CHECK_FALSE(take.gaps[0].filled);
  CHECK(take.gaps[1].joint == lfhd);
  CHECK(take.gaps[1].first == 10);
  CHECK(take.gaps[1].filled);
  CHECK(take.gaps[2].joint == strn);
  CHECK(take.gaps[2].first == 20);
  CHECK(take.gaps[2].last == 25);
  CHECK(take.gaps[2].filled);
  CHECK(take.gaps[3].joint == lank);
  CHECK(take.gaps[3].last == 80);
  CHECK_FALSE(take.gaps[3].filled);

  const auto pos = [&](const Take& t, int f, int j) { return t.local_at(f, j).translation; };
  CHECK((pos(take, 10, lfhd) - 0.5 * (pos(reference, 9, lfhd) + pos(reference, 11, lfhd))).norm() <
        1e-12);
  const Eigen::Vector3d a = pos(reference, 19, strn), c = pos(reference, 26, strn);
  CHECK((pos(take, 22, strn) - (a + (3.0 / 7.0) * (c - a))).norm() < 1e-12);
  CHECK(take.is_present(22, strn));
  // Long gap: absent, holding the nearest real sample; start gap holds the first real one.
  CHECK_FALSE(take.is_present(60, lank));
  CHECK(pos(take, 60, lank) == pos(reference, 49, lank));
  CHECK(pos(take, 70, lank) == pos(reference, 81, lank));
  CHECK_FALSE(take.is_present(2, strn));
  CHECK(pos(take, 2, strn) == pos(reference, 5, strn));
  CHECK(take.is_present(49, lank));
  bool nan_note = false;
  for (const std::string& n : take.notes)
    nan_note |= n.find("1 marker samples hold NaN") != std::string::npos;
  CHECK(nan_note);
}

TEST_CASE("C3D: synthetic int16 storage with analog samples, centimetres and Y_SCREEN") {
  Synthetic s;
  s.labels = {"A", "B  ", "C"};
  s.frames = 5;
  s.rate = 250.0f;
  s.scale = 0.25f;
  s.units = "cm";
  s.analog_per_frame = 7;
  s.extra_point_strings = {{"X_SCREEN", "+X"}, {"Y_SCREEN", "+Y"}};
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    for (int j = 0; j < 3; ++j) s.at(f, j) = Eigen::Vector3d(10.0 * f + j, -20.5 + j, 300.25 * j);
  }
  const Take take = parse_c3d(write_c3d(s), "synthetic.c3d");
  REQUIRE(take.skeleton.joint_count() == 3);
  CHECK(take.skeleton.joints[1].name == "B");
  CHECK(take.frame_count == 5);
  CHECK(take.fps == 250.0);
  // Y up as declared: lab axes kept; centimetres -> metres.
  for (int f = 0; f < s.frames; ++f) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d expect = s.at(f, j) / 100.0;
      CHECK((take.local_at(f, j).translation - expect).norm() < 1e-12);
    }
  }
  CHECK(take.skeleton.joints[2].rest_translation.z() == doctest::Approx(6.005));

  s.extra_point_strings = {{"Y_SCREEN", "-Z"}};
  const Take flipped = parse_c3d(write_c3d(s), "synthetic.c3d");
  // -Z up: (x, y, z) -> (x, -z, y).
  const Eigen::Vector3d p = s.at(3, 2) / 100.0;
  CHECK((flipped.local_at(3, 2).translation - Eigen::Vector3d(p.x(), -p.z(), p.y())).norm() <
        1e-12);
}

TEST_CASE("C3D: more than 255 markers continue their labels in POINT:LABELS2") {
  Synthetic s;
  for (int k = 0; k < 300; ++k) s.labels.push_back("M" + std::to_string(k));
  s.frames = 2;
  s.scale = -1.0f;
  s.resize();
  for (int j = 0; j < 300; ++j) s.at(1, j) = Eigen::Vector3d(j, 2 * j, 3 * j);
  const Take take = parse_c3d(write_c3d(s), "many.c3d");
  REQUIRE(take.skeleton.joint_count() == 300);
  CHECK(take.skeleton.joints[254].name == "M254");
  CHECK(take.skeleton.joints[255].name == "M255");
  CHECK(take.skeleton.joints[299].name == "M299");
  // No head/ankle markers and no Y_SCREEN: +Z assumed, (x, y, z) mm -> (x, z, -y) m.
  CHECK((take.local_at(1, 299).translation - Eigen::Vector3d(0.299, 0.897, -0.598)).norm() < 1e-9);
  bool assumed = false;
  for (const std::string& n : take.notes)
    assumed |= n.find("up axis +Z assumed") != std::string::npos;
  CHECK(assumed);
}

TEST_CASE("C3D: the up axis follows the head markers above the ankle markers") {
  Synthetic s;
  s.labels = {"Sub:LFHD", "Sub:RFHD", "Sub:LANK", "Sub:RANK"};
  s.frames = 3;
  s.scale = -1.0f;
  s.units = "m";
  s.resize();
  struct Case {
    Eigen::Vector3d up;
    Eigen::Matrix3d to_y_up;
    const char* label;
  };
  Eigen::Matrix3d plus_x, minus_y;
  plus_x << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  minus_y << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  for (const Case& c : {Case{{1, 0, 0}, plus_x, "+X"}, Case{{0, -1, 0}, minus_y, "-Y"}}) {
    for (int f = 0; f < s.frames; ++f) {
      const Eigen::Vector3d side(c.up.y() != 0 ? 0.1 : 0.0, 0.0, 0.1);
      s.at(f, 0) = 1.7 * c.up + side;
      s.at(f, 1) = 1.7 * c.up - side;
      s.at(f, 2) = 0.1 * c.up + side + Eigen::Vector3d(0, 0, 0.05 * f);
      s.at(f, 3) = 0.1 * c.up - side;
    }
    const Take take = parse_c3d(write_c3d(s), "axis.c3d");
    CAPTURE(c.label);
    for (int f = 0; f < s.frames; ++f) {
      for (int j = 0; j < 4; ++j) {
        CHECK((take.local_at(f, j).translation - c.to_y_up * s.at(f, j)).norm() < 1e-6);
      }
    }
    CHECK(take.local_at(0, 0).translation.y() == doctest::Approx(1.7));
    bool told = false;
    for (const std::string& n : take.notes) {
      told |= n.find(std::string("up axis ") + c.label + " from the head markers sitting 1.60 m") !=
              std::string::npos;
    }
    CHECK(told);
  }
}

TEST_CASE("C3D: gap rules on a synthetic marker track") {
  Synthetic s;
  s.labels = {"P", "Q"};
  s.frames = 60;
  s.scale = 0.1f;
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    s.at(f, 0) = Eigen::Vector3d(10.0 * f, 0, 0);
    s.at(f, 1) = Eigen::Vector3d(0, 0, 5.0 * f);
  }
  s.set_missing(0, 0, 2);    // touches the start: held, not filled
  s.set_missing(0, 10, 21);  // 12 frames: filled
  s.set_missing(0, 30, 42);  // 13 frames: held
  s.set_missing(0, 55, 59);  // touches the end: held
  s.set_missing(1, 0, 59);   // never seen
  const Take take = parse_c3d(write_c3d(s), "gaps.c3d");
  REQUIRE(take.gaps.size() == 5);
  const auto find_gap = [&](int joint, int first) {
    for (const Gap& g : take.gaps) {
      if (g.joint == joint && g.first == first) return g;
    }
    FAIL("no gap");
    return Gap{};
  };
  CHECK_FALSE(find_gap(0, 0).filled);
  CHECK(find_gap(0, 10).filled);
  CHECK(find_gap(0, 10).last == 21);
  CHECK_FALSE(find_gap(0, 30).filled);
  CHECK(find_gap(0, 30).last == 42);
  CHECK_FALSE(find_gap(0, 55).filled);
  CHECK_FALSE(find_gap(1, 0).filled);
  CHECK(find_gap(1, 0).last == 59);
  // Z-up assumed: x stays x. Marker P moves 10 mm per frame = 0.01 m.
  const auto x = [&](int f) { return take.local_at(f, 0).translation.x(); };
  CHECK(x(15) == doctest::Approx(0.15));  // interpolated along the straight track
  CHECK(take.is_present(15, 0));
  CHECK(x(1) == doctest::Approx(0.03));   // start gap holds frame 3
  CHECK(x(33) == doctest::Approx(0.29));  // long gap: nearest is frame 29
  CHECK(x(40) == doctest::Approx(0.43));  // ... or frame 43
  CHECK_FALSE(take.is_present(33, 0));
  CHECK(x(58) == doctest::Approx(0.54));
  CHECK_FALSE(take.is_present(20, 1));
  CHECK(take.local_at(20, 1).translation == Eigen::Vector3d::Zero());
}

TEST_CASE("C3D: committed synthetic fixtures match the writer and read in all three byte orders") {
  Synthetic s;
  s.labels = {"Sub:LFHD", "Sub:RFHD", "Sub:STRN", "Sub:LANK", "Sub:RANK"};
  s.frames = 40;
  s.rate = 60.0f;
  s.scale = 0.1f;
  s.analog_per_frame = 3;
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    const double t = f / 60.0;
    s.at(f, 0) = Eigen::Vector3d(100 + 50 * t, 80, 1750);
    s.at(f, 1) = Eigen::Vector3d(100 + 50 * t, -80, 1750);
    s.at(f, 2) = Eigen::Vector3d(150 + 50 * t, 0, 1350);
    s.at(f, 3) = Eigen::Vector3d(100 + 50 * t, 100, 90);
    s.at(f, 4) = Eigen::Vector3d(100, -100, 90 + 200 * std::sin(t * 6.0));
  }
  s.set_missing(2, 5, 9);
  s.set_missing(4, 20, 39);
  const std::string intel = write_c3d(s);
  Synthetic f = s;
  f.scale = -0.1f;
  const std::map<std::string, std::string> expected = {
      {"synthetic_intel_int16.c3d", intel},
      {"synthetic_dec_int16.c3d", convert(intel, Target::kDec)},
      {"synthetic_mips_float.c3d", convert(write_c3d(f), Target::kMips)}};
  const bool write = std::getenv("LABANSEG_WRITE_FIXTURES") != nullptr;
  for (const auto& entry : expected) {
    const std::string& name = entry.first;  // not a structured binding: CAPTURE uses a lambda
    const std::string& bytes = entry.second;
    CAPTURE(name);
    check_committed_fixture("tests/fixtures/c3d/" + name, bytes, write);
    const Take take = load_c3d(test::source_path("tests/fixtures/c3d/" + name));
    REQUIRE(take.skeleton.joint_count() == 5);
    CHECK(take.frame_count == 40);
    CHECK(take.fps == 60.0);
    REQUIRE(take.gaps.size() == 2);
    CHECK(take.gaps[0].filled);
    CHECK_FALSE(take.gaps[1].filled);
    // Z-up detected from the head markers; STRN at (150 + 50 t, 0, 1350) mm.
    const Eigen::Vector3d strn = take.local_at(30, 2).translation;
    CHECK(strn.x() == doctest::Approx(0.15 + 0.05 * 0.5).epsilon(1e-4));
    CHECK(strn.y() == doctest::Approx(1.35).epsilon(1e-4));
    CHECK(strn.z() == doctest::Approx(0.0).epsilon(1e-4));
  }
}
