// Ground-truth CSV: the real files in ../shared/data (extra columns ignored), seconds and frame
// headers, CRLF, and one-line PATH:LINE errors for every kind of bad row; the writer's output
// reads back unchanged.
#include "labanseg/authoring/io/truth_csv.h"

#include <doctest/doctest.h>

#include <fstream>

#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

using namespace labanseg;

namespace {

std::string error_of(const std::string& text, double fps = 30.0) {
  try {
    parse_truth_csv(text, "t.csv", fps);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the CMU 86_01 behaviour and motion files read as 0-based native frames and seconds") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::vector<TruthSpan> b =
      read_truth_csv(test::data_path("cmu86/86_01.behaviours.csv"), 120.0);
  REQUIRE(b.size() == 7);
  CHECK(b[0].label == "walk");
  CHECK(b[0].start_frame == 0);
  CHECK(b[0].end_frame == 549);
  CHECK(b[0].start_s == 0.0);
  CHECK(b[0].end_s == doctest::Approx(549.0 / 120.0));
  CHECK(b[5].label == "leg_kick");
  CHECK(b[6].label == "punch");
  CHECK(b[6].start_frame == 4065);
  CHECK(b[6].end_frame == 4578);  // the take's last frame (4579 frames)
  CHECK(b[6].annotator.empty());
  CHECK(b[6].arm.empty());
  for (std::size_t i = 1; i < b.size(); ++i) CHECK(b[i].start_frame == b[i - 1].end_frame + 1);

  const std::vector<TruthSpan> m =
      read_truth_csv(test::data_path("cmu86/86_01.motions.csv"), 120.0);
  REQUIRE(m.size() == 13);
  CHECK(m[0].label == "move");
  CHECK(m[0].start_frame == 27);
  CHECK(m[0].end_frame == 483);
  int kicks = 0;
  for (const TruthSpan& s : m) {
    if (s.label != "kick") continue;
    ++kicks;
    CHECK(s.end_s - s.start_s > 2.0);  // single kicks of 2.1-2.5 s
    CHECK(s.end_s - s.start_s < 2.6);
  }
  CHECK(kicks == 3);
}

TEST_CASE("the CMU 13_29 behaviour file (mocap6 labels) reads") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::vector<TruthSpan> s =
      read_truth_csv(test::data_path("cmu13/13_29.behaviours.csv"), 120.0);
  REQUIRE(s.size() == 6);
  CHECK(s[0].label == "JumpJack");
  CHECK(s[0].start_frame == 12);
  CHECK(s[5].label == "Squat");
  CHECK(s[5].end_frame == 4591);
  CHECK(s[5].end_s == doctest::Approx(4591.0 / 120.0));
}

TEST_CASE("a seconds header with annotators, CRLF, a BOM, blank lines and extra columns") {
  const std::string text =
      "\xEF\xBB\xBF"
      "Annotator, note ,START_S,end_s,label\r\n"
      "\r\n"
      "anna,first,0.5,1.25,reach\r\n"
      "ben,,2,3.01,punch\r\n";
  const std::vector<TruthSpan> s = parse_truth_csv(text, "t.csv", 30.0);
  REQUIRE(s.size() == 2);
  CHECK(s[0].start_s == 0.5);
  CHECK(s[0].end_s == 1.25);
  CHECK(s[0].start_frame == 15);
  CHECK(s[0].end_frame == 38);  // 37.5 rounds up
  CHECK(s[0].annotator == "anna");
  CHECK(s[0].label == "reach");
  CHECK(s[1].start_frame == 60);
  CHECK(s[1].end_frame == 90);
  CHECK(s[1].annotator == "ben");
  // Frames win when both are named; a row may stop after the last column it needs.
  const auto both =
      parse_truth_csv("start_s,end_s,start_frame,end_frame,label\n9,9,31,61\n", "t.csv", 30.0);
  REQUIRE(both.size() == 1);
  CHECK(both[0].start_frame == 30);
  CHECK(both[0].end_s == 2.0);
  CHECK(both[0].label.empty());
}

TEST_CASE("bad truth files fail with PATH:LINE and what was expected") {
  CHECK(error_of("") ==
        "t.csv:1: empty file; expected a header naming start_frame,end_frame or start_s,end_s");
  CHECK(error_of("label,start_frame,stop\nx,1,2\n") ==
        "t.csv:1: missing column end_frame (start_frame is there); found 'label,start_frame,stop'");
  CHECK(error_of("a,b\n1,2\n").find("t.csv:1: missing columns: the header must name") == 0);
  CHECK(error_of("start_frame,end_frame\n1,2\nx,4\n") ==
        "t.csv:3: start_frame 'x' is not a whole number (1-based native frame)");
  CHECK(error_of("start_frame,end_frame\n1,2.5\n") ==
        "t.csv:2: end_frame '2.5' is not a whole number (1-based native frame)");
  CHECK(error_of("start_frame,end_frame\n5,3\n") == "t.csv:2: end_frame 3 is before start_frame 5");
  CHECK(error_of("start_frame,end_frame\n-4,3\n") ==
        "t.csv:2: start_frame -4 is negative (frames are 1-based)");
  CHECK(error_of("start_frame,end_frame\n0,3\n") ==
        "t.csv:2: start_frame 0 is 0 (frames are 1-based)");
  CHECK(error_of("start_frame,end_frame\n1,99999999999\n")
            .find("t.csv:2: end_frame 99999999999 is too large") == 0);
  CHECK(error_of("label,start_frame,end_frame\r\nwalk,1\r\n") ==
        "t.csv:2: expected at least 3 fields, found 2");
  CHECK(error_of("start_s,end_s\n1.5,1.0\n") == "t.csv:2: end_s 1.0 is before start_s 1.5");
  CHECK(error_of("start_s,end_s\n-0.5,1.0\n") == "t.csv:2: start_s -0.5 is negative");
  CHECK(error_of("start_s,end_s\n0.5,nan\n") == "t.csv:2: end_s 'nan' is not a number of seconds");
  CHECK(error_of("start_s,end_s\n0.5,\n") == "t.csv:2: end_s '' is not a number of seconds");
  CHECK(error_of("start_frame,end_frame,start_frame\n") ==
        "t.csv:1: column 'start_frame' appears twice");
  CHECK(error_of("start_s,end_s\n0,1\n", 0.0)
            .find("t.csv: reading spans needs the take's frame rate") == 0);
  CHECK_THROWS_WITH_AS(read_truth_csv(test::scratch_dir("truth_csv") + "/none.csv", 30.0),
                       doctest::Contains("none.csv"), InputError);
}

TEST_CASE("the truth writer's files read back unchanged") {
  std::vector<TruthSpan> spans(2);
  spans[0].start_frame = 0;
  spans[0].end_frame = 44;
  spans[0].label = "punch";
  spans[0].arm = "left";
  spans[1].start_frame = 60;
  spans[1].end_frame = 120;
  spans[1].label = "kick";
  spans[1].arm = "right_leg";
  const std::string text = format_truth_csv(spans);
  CHECK(text == "start_frame,end_frame,label,arm\n1,45,punch,left\n61,121,kick,right_leg\n");
  const std::string path = test::scratch_dir("truth_csv_write") + "/t.csv";
  write_truth_csv(path, spans);
  const std::vector<TruthSpan> back = read_truth_csv(path, 30.0);
  REQUIRE(back.size() == 2);
  CHECK(back[1].start_frame == 60);
  CHECK(back[1].end_frame == 120);
  CHECK(back[1].end_s == 4.0);
  CHECK(back[1].label == "kick");
  CHECK(back[1].arm == "right_leg");

  spans[0].label = "a,b";
  CHECK_THROWS_WITH_AS(format_truth_csv(spans, "x.csv"),
                       doctest::Contains("x.csv: label 'a,b' contains a comma"), InputError);
  spans[0].label = "ok";
  spans[0].end_frame = -1;
  CHECK_THROWS_AS(format_truth_csv(spans), InputError);
}
