// Long gaps (track_gaps.h): which runs of invalid frames count, how they are named, and the LMA
// search never evaluating a candidate across one.
#include "labanseg/authoring/segmentation/track_gaps.h"

#include <doctest/doctest.h>

#include <cmath>

#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "test_data.h"

using namespace labanseg;

namespace {

BodyTracks tracks_with_invalid(int frames, const std::vector<std::pair<int, int>>& invalid) {
  BodyTracks t;
  t.fps = 30.0;
  t.native_fps = 120.0;
  t.native_frame_count = frames * 4;
  t.body.resize(static_cast<std::size_t>(frames));
  t.valid.assign(static_cast<std::size_t>(frames), 1);
  for (const auto& r : invalid) {
    for (int f = r.first; f <= r.second; ++f) t.valid[static_cast<std::size_t>(f)] = 0;
  }
  return t;
}

}  // namespace

TEST_CASE("long gaps: runs of at least 0.5 s of invalid frames, named in native frames and seconds") {
  // 14 frames (0.47 s): not long; 15 (0.5 s): long; a leading run of 20; a trailing run of 30.
  const BodyTracks t = tracks_with_invalid(300, {{0, 19}, {50, 63}, {100, 114}, {270, 299}});
  const std::vector<TrackGap> gaps = long_gaps(t);
  REQUIRE(gaps.size() == 3);
  CHECK(gaps[0].first30 == 0);
  CHECK(gaps[0].last30 == 19);
  CHECK(gaps[1].first30 == 100);
  CHECK(gaps[1].last30 == 114);
  CHECK(gaps[1].seconds == doctest::Approx(0.5));
  CHECK(gaps[1].start_s == doctest::Approx(100.0 / 30.0));
  CHECK(gaps[1].native_first == 401);  // 1-based native frames at 120 Hz
  CHECK(gaps[1].native_last == 457);
  CHECK(gaps[2].last30 == 299);
  CHECK(gaps[2].native_last == 1197);
  CHECK(describe_gap(gaps[1]) == "gap of 0.50 s without a valid pose at native frames 401-457 (3.33-3.83 s)");
  CHECK(long_gaps(t, 1.0).size() == 1);
  CHECK(long_gaps(tracks_with_invalid(100, {})).empty());
  BodyTracks no_flags = tracks_with_invalid(100, {});
  no_flags.valid.clear();
  CHECK(long_gaps(no_flags).empty());

  const std::vector<CandidateSpan> spans = gap_spans(gaps);
  CHECK(overlaps_gap(90, 100, spans));
  CHECK(overlaps_gap(114, 140, spans));
  CHECK_FALSE(overlaps_gap(20, 99, spans));
  CHECK_FALSE(overlaps_gap(115, 269, spans));
  std::vector<Segment> segments(4);
  segments[0].start_frame30 = 20, segments[0].end_frame30 = 99;
  segments[1].start_frame30 = 80, segments[1].end_frame30 = 130;   // across
  segments[2].start_frame30 = 105, segments[2].end_frame30 = 110;  // inside
  segments[3].start_frame30 = 115, segments[3].end_frame30 = 269;
  CHECK(drop_segments_in_gaps(segments, spans) == 2);
  REQUIRE(segments.size() == 2);
  CHECK(segments[0].end_frame30 == 99);
  CHECK(segments[1].start_frame30 == 115);
}

TEST_CASE("the LMA search evaluates no candidate across a gap and bounds candidates at its edges") {
  SyntheticModelShape shape;
  shape.inputs = {12, 10, 9, 8};
  shape.hidden = {3, 2, 4, 3};
  shape.max_shift = 2;
  const EffortModel model = load_synthetic_effort_model(shape);
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  std::vector<LimbFrame> frames = limb_frames(tracks, Limb::kRightArm);
  frames.resize(400);
  LmaOptions options;
  options.gaps = {{150, 179}};
  for (SearchMode mode : {SearchMode::kPruned, SearchMode::kDense}) {
    options.search = mode;
    const LmaLimbAnalysis a = analyse_limb_lma(model, frames, Limb::kRightArm, options);
    REQUIRE_FALSE(a.candidates.empty());
    for (const CandidateSpan& c : a.candidates) CHECK_FALSE(overlaps_gap(c.first, c.last, options.gaps));
    for (const Segment& s : a.segments) CHECK_FALSE(overlaps_gap(s.start_frame30, s.end_frame30, options.gaps));
    for (float d : a.ensemble.deviation) CHECK(std::isfinite(d));
    bool before = false, after = false;  // candidates reach the gap's edges
    for (const CandidateSpan& c : a.candidates) before |= c.last == 149, after |= c.first == 180;
    CHECK(before);
    CHECK(after);
  }
}
