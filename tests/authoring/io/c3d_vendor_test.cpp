// C3D files whose header and parameters disagree with each other or with the data, as capture
// vendors write them (the rules in c3d_loader.cpp): each must read the frames, markers and rate
// its data holds and name the disagreement in a note; only a file without one whole frame is
// refused. The files are written here (c3d_writer.h); those that seed the fuzzer are also
// committed under tests/fixtures/c3d and checked against the writer.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

#include "c3d_writer.h"
#include "labanseg/authoring/io/c3d_loader.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "take_compare.h"
#include "test_data.h"

using namespace labanseg;
using namespace labanseg::test;

namespace {

// Marker j at frame f in metres, Y up. Neither file below has head or ankle markers, so the
// loader assumes +Z up: (x, y, z) mm -> (x, z, -y) / 1000 m.
Eigen::Vector3d y_up_metres(const Eigen::Vector3d& lab_mm) {
  return Eigen::Vector3d(lab_mm.x(), lab_mm.z(), -lab_mm.y()) / 1000.0;
}

void check_position(const Take& take, const Synthetic& s, int f, int j) {
  CHECK((take.local_at(f, j).translation - y_up_metres(s.at(f, j))).norm() < 1e-4);
}

// The Optotrak export the issue describes: 54 markers in float storage at 30 fps whose header
// claims frames 1-1149 while the data section holds 29 frames (and POINT:FRAMES says 29).
Synthetic optotrak() {
  Synthetic s;
  for (int j = 1; j <= 54; ++j) s.labels.push_back("Marker_" + std::to_string(j));
  s.frames = 29;
  s.rate = 30.0f;
  s.scale = -7.8661418f;
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    for (int j = 0; j < 54; ++j) s.at(f, j) = Eigen::Vector3d(100.0 * j + f, 50.0 * j, 1000.0 + f);
  }
  s.stated.header_last = 1149;
  s.stated.frames_storage = CountStorage::kWord;
  s.stated.frames_value = 29;
  return s;
}

// One marker for `frames` frames in int16 storage at 100 fps; positions change every 1000
// frames so the committed files compress well.
Synthetic long_take(int frames) {
  Synthetic s;
  s.labels = {"M"};
  s.frames = frames;
  s.scale = 0.1f;
  s.resize();
  for (int f = 0; f < frames; ++f) s.at(f, 0) = Eigen::Vector3d(10.0 * (f / 1000), 20.0, 1000.0);
  return s;
}

// 70000 frames: the header's 16-bit words stop at frame 65535, POINT:FRAMES holds the count
// as a float (the C3D user guide's default for 65535 frames or more).
Synthetic frames_as_float() {
  Synthetic s = long_take(70000);
  s.stated.header_last = 65535;
  s.stated.frames_storage = CountStorage::kFloat;
  s.stated.frames_value = 70000;
  return s;
}

// 70000 frames the C-Motion way: POINT:FRAMES = 65535 and POINT:LONG_FRAMES the count.
Synthetic long_frames() {
  Synthetic s = long_take(70000);
  s.stated.header_last = 65535;
  s.stated.frames_storage = CountStorage::kWord;
  s.stated.frames_value = 65535;
  s.stated.long_frames = 70000.0f;
  return s;
}

// 300 markers with long names (LABELS holds 255, LABELS2 the rest) and descriptions for the
// first 255 only.
Synthetic labels2() {
  Synthetic s;
  for (int k = 0; k < 300; ++k) {
    const std::string n = std::to_string(1000 + k).substr(1);
    s.labels.push_back("Performer:Marker_" + n);
    if (k < 255) s.stated.descriptions.push_back("Marker number " + n + " on the suit");
  }
  s.frames = 3;
  s.rate = 120.0f;
  s.scale = -0.1f;
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    for (int j = 0; j < 300; ++j) s.at(f, j) = Eigen::Vector3d(j, 2.0 * j + f, 500.0 + j);
  }
  return s;
}

// Five markers in int16 storage at 100 fps for 200 frames: the base of the one-disagreement
// files below. Long enough that each wrong reading moves the end of the data by more than one
// 512-byte block (a sixth marker: 200 x 8 bytes), or the file's size could not tell them apart.
Synthetic small_take() {
  Synthetic s;
  s.labels = {"A", "B", "C", "D", "E"};
  s.frames = 200;
  s.scale = 0.5f;
  s.resize();
  for (int f = 0; f < s.frames; ++f) {
    for (int j = 0; j < 5; ++j) s.at(f, j) = Eigen::Vector3d(10.0 * f, 100.0 * j, 800.0 + j);
  }
  s.stated.frames_storage = CountStorage::kWord;
  s.stated.frames_value = 200;
  return s;
}

Synthetic used_6_data_5() {
  Synthetic s = small_take();
  s.stated.used = 6;
  return s;
}

Synthetic scale_int_data_float() {
  Synthetic s = small_take();
  s.scale = -0.5f;             // the data: floats
  s.stated.point_scale = 0.5f;  // POINT:SCALE: int16
  return s;
}

Synthetic rate_100_header_120() {
  Synthetic s = small_take();
  s.stated.header_rate = 120.0f;
  return s;
}

Synthetic data_start_wrong() {
  Synthetic s = small_take();
  s.stated.data_start_shift = 3;  // POINT:DATA_START three blocks past the data
  return s;
}

// 2 analog channels at 1000 Hz (10 samples per frame each) in the data, header word 3 = 0.
Synthetic analog_header_0() {
  Synthetic s = small_take();
  s.analog_per_frame = 20;
  s.stated.header_analog = 0;
  s.stated.analog_used_rate = {{2, 1000.0f}};
  return s;
}

const std::map<std::string, Synthetic (*)()>& committed_fixtures() {
  static const std::map<std::string, Synthetic (*)()> fixtures = {
      {"vendor_optotrak_header_1149_data_29.c3d", optotrak},
      {"vendor_frames_float_70000.c3d", frames_as_float},
      {"vendor_long_frames_70000.c3d", long_frames},
      {"vendor_labels2_descriptions.c3d", labels2},
      {"vendor_used_6_data_5.c3d", used_6_data_5},
      {"vendor_scale_int_data_float.c3d", scale_int_data_float},
      {"vendor_rate_100_header_120.c3d", rate_100_header_120},
      {"vendor_data_start_wrong.c3d", data_start_wrong},
      {"vendor_analog_header_0.c3d", analog_header_0}};
  return fixtures;
}

Take read(const Synthetic& s) {
  return parse_c3d(write_c3d(s), "vendor.c3d");
}

}  // namespace

TEST_CASE("C3D vendors: a header claiming 1149 frames over 29 frames of data reads 29") {
  const Synthetic s = optotrak();
  const Take take = read(s);
  CHECK(take.frame_count == 29);
  CHECK(take.skeleton.joint_count() == 54);
  CHECK(take.fps == 30.0);
  CHECK(take.skeleton.joints[53].name == "Marker_54");
  check_position(take, s, 28, 53);
  CHECK(has_note(take, "frames: POINT:FRAMES says 29, header words 4-5 (frames 1-1149) says "
                       "1149; using 29 from POINT:FRAMES, which the data section fits"));
  CHECK(has_note(take, "C3D: 54 markers, float storage, Intel processor, frames 1-29"));

  SUBCASE("also when POINT:FRAMES claims 1149") {
    Synthetic claims_1149 = optotrak();
    claims_1149.stated.frames_value = 1149;
    const Take t = read(claims_1149);
    CHECK(t.frame_count == 29);
    check_position(t, s, 28, 53);
    CHECK(has_note(t, "the data section holds 29 whole frames, not the 1149 claimed by "
                      "POINT:FRAMES and header words 4-5 (frames 1-1149): reading 29"));
  }
}

TEST_CASE("C3D vendors: more than 65535 frames, counted in POINT:FRAMES, LONG_FRAMES or TRIAL") {
  const Synthetic base = long_take(70000);
  const auto check_long = [&](const Take& take) {
    CHECK(take.frame_count == 70000);
    CHECK(take.skeleton.joint_count() == 1);
    CHECK(take.fps == 100.0);
    check_position(take, base, 69999, 0);  // (690, 20, 1000) mm
    CHECK(take.local_at(69999, 0).translation.x() == doctest::Approx(0.69));
    CHECK(has_note(take, "frames 1-70000"));
  };
  SUBCASE("POINT:FRAMES as a float") {
    const Take take = read(frames_as_float());
    check_long(take);
    CHECK(has_note(take, "frames: POINT:FRAMES says 70000, header words 4-5 (frames 1-65535) "
                         "says 65535; using 70000 from POINT:FRAMES, which the data section "
                         "fits"));
  }
  SUBCASE("POINT:FRAMES = 65535 and POINT:LONG_FRAMES") {
    const Take take = read(long_frames());
    check_long(take);
    CHECK(has_note(take, "frames: POINT:LONG_FRAMES says 70000, POINT:FRAMES and header words 4-5 "
                         "(frames 1-65535) say 65535; using 70000 from POINT:LONG_FRAMES"));
  }
  SUBCASE("POINT:FRAMES = 65535 and the TRIAL fields (two 16-bit words each)") {
    Synthetic s = long_take(70000);
    s.stated.header_last = 65535;
    s.stated.frames_storage = CountStorage::kWord;
    s.stated.frames_value = 65535;
    s.stated.trial = {{1u, 70000u}};  // 70000 = 0x0001'1170: words 0x1170, 0x0001
    const Take take = read(s);
    check_long(take);
    CHECK(has_note(take, "using 70000 from TRIAL:ACTUAL_START_FIELD/END_FIELD (frames 1-70000)"));
  }
}

TEST_CASE("C3D vendors: 40000 frames in POINT:FRAMES and header words read as unsigned") {
  Synthetic s = long_take(40000);  // 40000 as a signed 16-bit word is -25536
  s.stated.frames_storage = CountStorage::kWord;
  s.stated.frames_value = 40000;
  const Take take = read(s);
  CHECK(take.frame_count == 40000);
  CHECK(take.fps == 100.0);
  check_position(take, s, 39999, 0);
  CHECK(has_note(take, "frames 1-40000"));
  for (const std::string& n : take.notes) CHECK(n.find("frames:") == std::string::npos);
}

TEST_CASE("C3D vendors: long labels continued in LABELS2, descriptions for some markers") {
  const Synthetic s = labels2();
  const Take take = read(s);
  REQUIRE(take.skeleton.joint_count() == 300);
  CHECK(take.frame_count == 3);
  CHECK(take.fps == 120.0);
  CHECK(take.skeleton.joints[254].name == "Performer:Marker_254");
  CHECK(take.skeleton.joints[255].name == "Performer:Marker_255");
  CHECK(take.skeleton.joints[299].name == "Performer:Marker_299");
  check_position(take, s, 2, 299);
  CHECK(has_note(take, "POINT:DESCRIPTIONS describes 255 of the 300 markers"));

  SUBCASE("descriptions continued in DESCRIPTIONS2 cover every marker: no note") {
    Synthetic all = labels2();
    all.stated.descriptions = all.labels;
    const Take t = read(all);
    for (const std::string& n : t.notes) CHECK(n.find("DESCRIPTIONS") == std::string::npos);
  }
}

TEST_CASE("C3D vendors: POINT:USED, SCALE, RATE, DATA_START and analog layout against the data") {
  const Synthetic base = small_take();
  const auto check_small = [&](const Take& take, double fps) {
    CHECK(take.frame_count == 200);
    CHECK(take.skeleton.joint_count() == 5);
    CHECK(take.fps == fps);
    check_position(take, base, 199, 4);  // (1990, 400, 804) mm
    CHECK(take.local_at(199, 4).translation.x() == doctest::Approx(1.99));
  };
  SUBCASE("the file as written agrees with itself: no note") {
    const Take take = read(base);
    check_small(take, 100.0);
    CHECK(take.notes.size() == 2);  // the C3D summary and the up axis
  }
  SUBCASE("POINT:USED 6, header and data 5") {
    const Take take = read(used_6_data_5());
    check_small(take, 100.0);
    CHECK(has_note(take, "markers: POINT:USED says 6, header word 2 says 5; using 5 from header "
                         "word 2, which the data section fits"));
  }
  SUBCASE("header 4 markers, POINT:USED and data 5") {
    Synthetic s = small_take();
    s.stated.header_points = 4;
    const Take take = read(s);
    check_small(take, 100.0);
    CHECK(has_note(take, "markers: POINT:USED says 5, header word 2 says 4; using 5 from "
                         "POINT:USED, which the data section fits"));
  }
  SUBCASE("POINT:SCALE says int16, header and data float") {
    const Take take = read(scale_int_data_float());
    check_small(take, 100.0);
    CHECK(has_note(take, "point scale (negative: float storage): POINT:SCALE says 0.5, header "
                         "words 7-8 says -0.5; using -0.5 from header words 7-8, which the data "
                         "section fits"));
    CHECK(has_note(take, "5 markers, float storage"));
  }
  SUBCASE("POINT:SCALE says float, header and data int16") {
    Synthetic s = small_take();
    s.stated.point_scale = -0.5f;
    const Take take = read(s);
    check_small(take, 100.0);
    CHECK(has_note(take, "using 0.5 from header words 7-8, which the data section fits"));
    CHECK(has_note(take, "5 markers, int16 storage"));
  }
  SUBCASE("POINT:RATE 100, header 120: the parameter, as reference readers read it") {
    const Take take = read(rate_100_header_120());
    check_small(take, 100.0);
    CHECK(has_note(take, "frame rate: POINT:RATE says 100, header words 11-12 says 120; using 100 "
                         "from POINT:RATE"));
  }
  SUBCASE("POINT:DATA_START three blocks past the data, the header right") {
    const Take take = read(data_start_wrong());
    check_small(take, 100.0);
    CHECK(has_note(take, "data start block: POINT:DATA_START says 6, header word 9 says 3; using 3 "
                         "from header word 9, which the data section fits"));
  }
  SUBCASE("header word 9 one block before the data, POINT:DATA_START right") {
    Synthetic s = small_take();
    s.stated.header_block_shift = -1;
    const Take take = read(s);
    check_small(take, 100.0);
    CHECK(has_note(take, "using 3 from POINT:DATA_START, which the data section fits"));
  }
  SUBCASE("20 analog samples per frame: ANALOG:USED x RATE / frame rate, header word 3 = 0") {
    const Take take = read(analog_header_0());
    check_small(take, 100.0);
    CHECK(has_note(take, "analog samples per frame: ANALOG:USED x ANALOG:RATE / frame rate says "
                         "20, header word 3 says 0; using 20 from ANALOG:USED x ANALOG:RATE / "
                         "frame rate, which the data section fits"));
  }
}

TEST_CASE("C3D vendors: a file without one whole frame of data is refused in one line") {
  const std::string bytes = write_c3d(optotrak());
  const std::size_t data_at = (std::size_t(get_u16(bytes, 16)) - 1) * 512;
  try {
    parse_c3d(bytes.substr(0, data_at + 100), "short.c3d");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what == "short.c3d: byte " + std::to_string(data_at) +
                      ": the data section should hold 25056 bytes (29 frames x 54 markers, "
                      "float) but 100 bytes are present");
  }
}

TEST_CASE("C3D vendors: committed fixtures (fuzz seeds) match the writer and read") {
  const bool write = std::getenv("LABANSEG_WRITE_FIXTURES") != nullptr;
  for (const auto& entry : committed_fixtures()) {
    const std::string& name = entry.first;  // not a structured binding: CAPTURE uses a lambda
    CAPTURE(name);
    const Synthetic s = entry.second();
    check_committed_fixture("tests/fixtures/c3d/" + name, write_c3d(s), write);
    const Take take = load_c3d(test::source_path("tests/fixtures/c3d/" + name));
    CHECK(take.frame_count == s.frames);
    CHECK(take.skeleton.joint_count() == static_cast<int>(s.labels.size()));
  }
}
