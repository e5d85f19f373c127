// Frame accuracy (Krüger et al. 2017) and motion-type purity (type_metrics.h) on hand-made
// behaviours and truth with known answers, and on CMU 86_01 and 13_29 with labanseg's behaviours.
#include "labanseg/authoring/evaluation/type_metrics.h"

#include <doctest/doctest.h>

#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// 120 Hz native, 30 Hz tracks of `frames30` frames (only the timing matters here).
BodyTracks timing(int frames30) {
  BodyTracks t;
  t.fps = 30.0;
  t.native_fps = 120.0;
  t.native_frame_count = frames30 * 4;
  t.body.resize(static_cast<std::size_t>(frames30));
  t.world = t.body;
  return t;
}

TruthSpan span(int first, int last, const std::string& label) {  // native, 0-based
  TruthSpan s;
  s.start_frame = first;
  s.end_frame = last;
  s.start_s = first / 120.0;
  s.end_s = last / 120.0;
  s.label = label;
  return s;
}

}  // namespace

TEST_CASE("frame accuracy: types mapped to labels one-to-one, the boundary's window tolerated") {
  const BodyTracks t = timing(300);  // 10 s
  // Truth: walk 0-3.33 s, jump 3.33-6.67 s, walk 6.67-10 s (native frames).
  const std::vector<TruthSpan> truth = {span(0, 399, "walk"), span(400, 799, "jump"), span(800, 1199, "walk")};
  // Exactly right, with other type numbers: 100 %.
  std::vector<Behaviour> right = {{0, 99, 1, 1.0}, {100, 199, 0, 1.0}, {200, 299, 1, 1.0}};
  FrameAccuracy a = behaviour_frame_accuracy(right, t, truth);
  CHECK(a.frames == 1200);
  CHECK(a.strict == 1200);
  CHECK(a.label_of_type == std::vector<std::string>{"jump", "walk"});
  // The jump starts 0.25 s late (30 native frames wrong): strict loses them, tolerant (within
  // 0.5 s of the boundary) keeps them.
  std::vector<Behaviour> late = {{0, 106, 0, 1.0}, {107, 199, 1, 1.0}, {200, 299, 0, 1.0}};
  a = behaviour_frame_accuracy(late, t, truth);
  CHECK(a.frames - a.strict == doctest::Approx(28).epsilon(0.1));
  CHECK(a.tolerant == a.frames);
  // A third type for the second walk: mapped to nothing (one-to-one), its frames are wrong.
  std::vector<Behaviour> split = {{0, 99, 0, 1.0}, {100, 199, 1, 1.0}, {200, 299, 2, 1.0}};
  a = behaviour_frame_accuracy(split, t, truth);
  CHECK(a.types == 3);
  CHECK(a.strict == 800);
  CHECK((a.label_of_type[0].empty() != a.label_of_type[2].empty()));  // one walk type is left unmapped
  // The annotator's window replaces the tolerance: a window of frames 380-420 only.
  std::vector<TruthSpan> windowed = truth;
  windowed[0].end_window_lo = 380;
  windowed[0].end_window_hi = 420;
  a = behaviour_frame_accuracy(late, t, windowed, 0.5);
  CHECK(a.tolerant < a.frames);
  CHECK(a.tolerant >= a.strict + 20);
}

TEST_CASE("motion type purity: each segment takes the label it overlaps most") {
  const BodyTracks t = timing(300);
  const std::vector<TruthSpan> truth = {span(0, 399, "kick"), span(400, 799, "punch"), span(800, 1199, "kick")};
  std::vector<Segment> segments(4);
  const int spans[4][3] = {{5, 90, 0}, {105, 190, 1}, {205, 290, 0}, {110, 180, 0}};  // the last: a punch typed as kick
  for (int i = 0; i < 4; ++i) {
    segments[static_cast<std::size_t>(i)].start_frame30 = spans[i][0];
    segments[static_cast<std::size_t>(i)].end_frame30 = spans[i][1];
    segments[static_cast<std::size_t>(i)].type = spans[i][2];
  }
  const TypePurity p = motion_type_purity(segments, t, truth);
  CHECK(p.segments == 4);
  CHECK(p.pure == 3);
  CHECK(p.types == 2);
  CHECK(p.labels == 2);
  segments[0].type = -1;  // not grouped: left out
  CHECK(motion_type_purity(segments, t, truth).segments == 3);
}

TEST_CASE("behaviours on CMU 86_01 and 13_29 against their behaviour truth") {
  LABANSEG_REQUIRE_SHARED_DATA();
  for (const char* name : {"cmu86/86_01", "cmu13/13_29"}) {
    const Take take = load_take(test::data_path(std::string(name) + ".amc"));
    const BodyTracks tracks = make_body_tracks(take, take_roles(take));
    const std::vector<TruthSpan> truth = read_truth_csv(test::data_path(std::string(name) + ".behaviours.csv"), take.fps);
    const BehaviourSegmentation b = find_behaviours(tracks);
    REQUIRE(!b.behaviours.empty());
    // The behaviours tile the take.
    CHECK(b.behaviours.front().start_frame30 == 0);
    CHECK(b.behaviours.back().end_frame30 == tracks.frame_count() - 1);
    for (std::size_t k = 1; k < b.behaviours.size(); ++k) {
      CHECK(b.behaviours[k].start_frame30 == b.behaviours[k - 1].end_frame30 + 1);
      CHECK(b.behaviours[k].type != b.behaviours[k - 1].type);  // neighbours of one type are joined
    }
    const FrameAccuracy a = behaviour_frame_accuracy(b.behaviours, tracks, truth);
    MESSAGE(std::string(name) << ": " << b.behaviours.size() << " behaviours of " << b.types << " types; frame accuracy strict "
                 << 100.0 * a.strict_share() << " %, tolerant " << 100.0 * a.tolerant_share() << " %");
    CHECK(a.tolerant >= a.strict);
    CHECK(a.strict_share() > 0.5);  // well above one label for the whole take (24 % on 13_29)
    // 86_01 at the shipped settings meets Krüger et al.'s 90 % strict / 99 % tolerant (96.8 /
    // 99.6 %, docs/behaviours.md); 13_29 does not (87.6 / 91.0 %: the shorter novelty kernel
    // the style-run chains chose splits its exercises differently).
    if (std::string(name) == "cmu86/86_01") {
      CHECK(a.strict_share() >= 0.9);
      CHECK(a.tolerant_share() >= 0.99);
    }
  }
}
