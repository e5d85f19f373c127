// The segments JSON (segments_file.h) keeps motion types: written when a segment has one, read
// back, absent for untyped segments, and a bad type is a one-line error naming the segment.
#include "labanseg/authoring/segmentation/segments_file.h"

#include <doctest/doctest.h>

#include <fstream>

#include "expect_input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

TEST_CASE("segments file: motion types round-trip, untyped segments carry none") {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  std::vector<Segment> segments(2);
  segments[0].start_frame30 = 10, segments[0].end_frame30 = 50, segments[0].type = 3, segments[0].type_similarity = 0.75;
  segments[1].start_frame30 = 60, segments[1].end_frame30 = 90;  // untyped
  const std::string path = test::scratch_dir("segments_file") + "/s.json";
  write_segments_file(path, make_segments_file("sample.bvh", tracks, "lma", {}, segments));
  const SegmentsFile back = read_segments_file(path);
  REQUIRE(back.segments.size() == 2u);
  CHECK(back.segments[0].segment.type == 3);
  CHECK(back.segments[0].segment.type_similarity == doctest::Approx(0.75));
  CHECK(back.segments[1].segment.type == -1);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("\"type\": 3") != std::string::npos);
  CHECK(text.find("\"type\"") == text.rfind("\"type\""));  // only the typed segment has one

  // A negative type or a similarity outside [0, 1]: the segment is named.
  std::string bad = text;
  bad.replace(bad.find("\"type\": 3"), 9, "\"type\": -2");
  const std::string bad_path = test::scratch_dir("segments_file_bad") + "/s.json";
  std::ofstream(bad_path) << bad;
  test::expect_input_error([&] { read_segments_file(bad_path); }, "segment 1: type must be >= 0");
}
