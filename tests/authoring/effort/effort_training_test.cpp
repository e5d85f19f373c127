// Training and cross-validation end to end: synthetic sets with known answers, and the real
// perform-effort corpus (labels from file names, the acting arm, features that carry Time).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>

#include "effort_synthetic.h"
#include "labanseg/authoring/effort/effort_corpus.h"
#include "labanseg/authoring/effort/effort_cross_validation.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/runtime/feature_bank.h"
#include "test_data.h"

using namespace labanseg;

TEST_CASE(
    "leave-one-action-out on synthetic data beats the majority class and needs per-group "
    "standardisation") {
  const EffortTrainingSet set = test::synthetic_effort_set(40, 3, 30);
  EffortTrainOptions o = test::fast_effort_options();
  o.fixed_hidden = 3;
  const EffortCvResult r = effort_leave_one_action_out(set, o);
  CHECK(r.protocol == "leave-one-action-out");
  CHECK(r.clips == 120);
  REQUIRE(r.selections.size() == 3);
  CHECK(r.group_clips == std::vector<int>{40, 40, 40});
  int confusion_total = 0;
  for (int t = 0; t < 3; ++t) {
    for (int p = 0; p < 3; ++p) confusion_total += r.confusion[0][t][p];
  }
  CHECK(confusion_total == 120);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    CHECK(r.accuracy(f) > 0.7);  // a threshold on the carrier alone reaches about 0.9
    // Each fold's selection found the factor's carrier feature.
    for (const EffortSelection& s : r.selections) CHECK(s.factor[f].ranked[0] == f);
    CHECK(r.majority_rate(f) < 0.45);
  }
  // The group offsets (3 units per action) break a classifier standardised with one set of
  // statistics when a new action arrives.
  o.per_group_standardization = false;
  const EffortCvResult global = effort_leave_one_action_out(set, o, &r.selections);
  CHECK(global.mean_accuracy() < r.mean_accuracy());
}

TEST_CASE("leave-one-out on synthetic data with a given selection") {
  const EffortTrainingSet set = test::synthetic_effort_set(20, 3, 20);
  EffortTrainOptions o = test::fast_effort_options();
  o.fixed_k = 4;
  o.fixed_hidden = 2;
  const EffortCvResult r = effort_leave_one_out(set, o);
  CHECK(r.clips == 60);
  CHECK(r.mean_accuracy() > 0.75);
  const EffortCvResult again = effort_leave_one_out(set, o, &r.selections[0]);
  CHECK(again.outputs == r.outputs);  // deterministic, and reuse of the selection changes nothing
}

TEST_CASE("shifted windows move the clip boundaries and never shrink below the minimum") {
  int first = 0, last = 0;
  effort_shifted_window(40, -5, 5, first, last);
  CHECK(first == -5);
  CHECK(last == 44);
  effort_shifted_window(40, 3, -2, first, last);
  CHECK(first == 3);
  CHECK(last == 37);
  // A 9-frame clip (the corpus has some) under the largest inward shifts: [5, 3] would cross.
  effort_shifted_window(9, 5, -5, first, last);
  CHECK(last - first + 1 == kEffortMinWindowFrames);
  CHECK(first == 2);
  CHECK(last == 5);
  effort_shifted_window(9, 2, -3, first, last);  // [2, 5]: exactly the minimum, kept
  CHECK(first == 2);
  CHECK(last == 5);
}

TEST_CASE("clip names give the action and the labels in the paper's factor order") {
  std::string action;
  int label[4];
  REQUIRE(parse_effort_clip_name("Picking_-1_0_1_-1", action, label));
  CHECK(action == "Picking");
  CHECK(label[int(EffortFactor::kSpace)] == 0);   // file 1st: space -1
  CHECK(label[int(EffortFactor::kWeight)] == 1);  // file 2nd: weight 0
  CHECK(label[int(EffortFactor::kTime)] == 2);    // file 3rd: time +1
  CHECK(label[int(EffortFactor::kFlow)] == 0);    // file 4th: flow -1
  REQUIRE(parse_effort_clip_name("big_wave_1_1_0_0", action, label));
  CHECK(action == "big_wave");
  std::string why;
  CHECK_FALSE(parse_effort_clip_name("Picking_-1_0_1", action, label, &why));
  CHECK(why.find("<action>_<space>_<weight>_<time>_<flow>") != std::string::npos);
  CHECK_FALSE(parse_effort_clip_name("Picking_-1_0_2_1", action, label, &why));
  CHECK(why.find("'2'") != std::string::npos);
  CHECK_FALSE(parse_effort_clip_name("_1_0_1_1", action, label, &why));
}

TEST_CASE("a corpus folder without clips, or with a badly named clip, is an error") {
  const std::string dir = test::scratch_dir("effort_corpus_bad");
  CHECK_THROWS_WITH_AS(load_effort_corpus(dir), doctest::Contains("no .bvh clips"), InputError);
  CHECK_THROWS_WITH_AS(load_effort_corpus(dir + "/nope"), doctest::Contains("not a folder"),
                       InputError);
  std::FILE* f = std::fopen((dir + "/oops.bvh").c_str(), "w");
  REQUIRE(f != nullptr);
  std::fputs("HIERARCHY\n", f);
  std::fclose(f);
  CHECK_THROWS_WITH_AS(load_effort_corpus(dir), doctest::Contains("oops.bvh"), InputError);
}

TEST_CASE(
    "real clips: the acting arm, mirrored tracks and features that tell sudden from sustained") {
  LABANSEG_REQUIRE_SHARED_DATA();
  // Same action and settings but Time: sustained (-1) vs sudden (+1).
  const EffortClip sustained =
      load_effort_clip(test::data_path("perform-effort/Picking_-1_-1_-1_0.bvh"));
  const EffortClip sudden =
      load_effort_clip(test::data_path("perform-effort/Picking_-1_-1_1_0.bvh"));
  CHECK(sustained.action == "Picking");
  CHECK(sustained.label[int(EffortFactor::kTime)] == 0);
  CHECK(sudden.label[int(EffortFactor::kTime)] == 2);
  // data/README.md: sustained clips average 109 frames, sudden ones 36.
  CHECK(sustained.track.size() > 2 * sudden.track.size());
  for (const EffortClip* c : {&sustained, &sudden}) {
    CHECK(std::max(c->right_wrist_path, c->left_wrist_path) > 0.0);
    CHECK((c->arm == Limb::kLeftArm) == (c->left_wrist_path > c->right_wrist_path));
    // The track is presented as a right arm: the shoulder sits on the body's right (-X).
    CHECK(c->track[0].proximal.x < 0.f);
  }
  // Mean distal speed over the clip: the sudden clip moves faster.
  const int speed = FeatureBank::find_feature("distal.velocity.magnitude.uniform.mean");
  REQUIRE(speed >= 0);
  const std::vector<float> a = clip_features(Span<const LimbFrame>(sustained.track), 0, 0,
                                             static_cast<int>(sustained.track.size()) - 1);
  const std::vector<float> b = clip_features(Span<const LimbFrame>(sudden.track), 0, 0,
                                             static_cast<int>(sudden.track.size()) - 1);
  CHECK(b[static_cast<std::size_t>(speed)] > a[static_cast<std::size_t>(speed)]);
}

TEST_CASE("a real training set: every clip, action and shift") {
  LABANSEG_REQUIRE_SHARED_DATA();
  std::vector<EffortClip> clips;
  for (const char* name :
       {"Pointing_0_0_0_0", "Pointing_1_1_-1_0", "waving_-1_0_1_1", "waving_1_-1_0_-1"}) {
    clips.push_back(
        load_effort_clip(test::data_path(std::string("perform-effort/") + name + ".bvh")));
  }
  const EffortTrainingSet set = make_effort_training_set(clips, 2, 2);
  CHECK(set.clip_count() == 4);
  CHECK(set.group_names == std::vector<std::string>{"Pointing", "waving"});
  CHECK(set.group == std::vector<int>{0, 0, 1, 1});
  CHECK(set.feature_count == FeatureBank::feature_count());
  CHECK(set.unshifted.rows() == 4);
  CHECK(set.unshifted.cols() == set.feature_count);
  CHECK(set.unshifted.allFinite());
  // Shifted windows read held poses beyond the clip, and differ from the unshifted one.
  const std::vector<int> cols = {0, 100, 2000};
  const Eigen::MatrixXd shifted = set.features(-2, 2, cols);
  const Eigen::MatrixXd same = set.features(0, 0, cols);
  CHECK(shifted.allFinite());
  CHECK(same(1, 1) == doctest::Approx(set.unshifted(1, 100)));
  CHECK((shifted - same).norm() > 0.0);
  CHECK_THROWS_AS(set.features(3, 0, cols), std::invalid_argument);
}
