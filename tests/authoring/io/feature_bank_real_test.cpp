// FeatureBank on real mocap: a PERFORM Effort throw (BVH, 30 fps) through the loader, roles,
// 30 Hz body frame and limb views, compared feature by feature with the direct reference.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/runtime/feature_bank.h"
#include "labanseg/runtime/limb.h"
#include "runtime/features/feature_bank_reference.h"
#include "test_data.h"

using namespace labanseg;

namespace {

// There is no neutral (0_0_0_0) throw in the corpus; this is the longest throw (117 frames).
const char* kThrow = "perform-effort/throwing_-1_-1_-1_0.bvh";

float feature(const std::vector<float>& values, const char* name) {
  const int i = FeatureBank::find_feature(name);
  REQUIRE_MESSAGE(i >= 0, name);
  return values[static_cast<std::size_t>(i)];
}

}  // namespace

TEST_CASE("feature bank agrees with the direct reference on a real throw, both arms") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path(kThrow));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  const int frames = tracks.frame_count();
  REQUIRE(frames > 100);
  const int pad = 5;
  for (Limb limb : {Limb::kRightArm, Limb::kLeftArm}) {
    const std::string name = limb_name(limb);
    CAPTURE(name);
    const std::vector<LimbFrame> track = limb_track_of(tracks, limb);
    FeatureBank bank;
    REQUIRE(bank.prepare(Span<const LimbFrame>(track), pad) == Status::kOk);
    std::mt19937 rng(limb == Limb::kRightArm ? 1u : 2u);
    std::vector<std::pair<int, int>> ranges = {
        {-pad, frames - 1 + pad}, {0, frames - 1}, {0, 1}, {frames - 3, frames + 2}};
    while (ranges.size() < 24) {
      const int first = std::uniform_int_distribution<int>(-pad, frames - 21)(rng);
      const int length = std::uniform_int_distribution<int>(20, 100)(rng);
      ranges.emplace_back(first, std::min(first + length - 1, frames - 1 + pad));
    }
    const test::FeatureBankReference ref(track);
    const test::ReferenceComparison cmp = test::compare_with_reference(bank, ref, ranges, 1e-4);
    MESSAGE(name << ": compared " << cmp.compared << " values, worst relative error "
                 << cmp.worst_relative << " (" << cmp.worst << ")");
    CHECK(cmp.compared == FeatureBank::feature_count() * static_cast<int>(ranges.size()));
    CHECK_MESSAGE(cmp.failures == 0, cmp.failed);
  }
}

TEST_CASE("on a real throw the wrist moves faster and farther than the shoulder") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Take take = load_take(test::data_path(kThrow));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  // The throwing arm is the one whose wrist travels farther in the body frame.
  FeatureBank right, left;
  const std::vector<LimbFrame> rt = limb_track_of(tracks, Limb::kRightArm);
  const std::vector<LimbFrame> lt = limb_track_of(tracks, Limb::kLeftArm);
  REQUIRE(right.prepare(Span<const LimbFrame>(rt), 0) == Status::kOk);
  REQUIRE(left.prepare(Span<const LimbFrame>(lt), 0) == Status::kOk);
  const int last = tracks.frame_count() - 1;
  std::vector<float> fr(static_cast<std::size_t>(FeatureBank::feature_count()));
  std::vector<float> fl(fr.size());
  REQUIRE(right.evaluate(0, last, Span<float>(fr)) == Status::kOk);
  REQUIRE(left.evaluate(0, last, Span<float>(fl)) == Status::kOk);
  const char* path = "distal.velocity.magnitude.uniform.sum";  // path length, body units
  const std::vector<float>& f = feature(fr, path) >= feature(fl, path) ? fr : fl;
  for (float v : f) REQUIRE(std::isfinite(v));
  CHECK(feature(f, "distal.velocity.magnitude.uniform.max") >
        2.f * feature(f, "proximal.velocity.magnitude.uniform.max"));
  CHECK(feature(f, "distal.displacement.magnitude.uniform.max") >
        feature(f, "proximal.displacement.magnitude.uniform.max"));
  // A throw is not a straight line, and the chord is no longer than the path.
  CHECK(feature(f, "distal.path_deviation.value.uniform.max") > 0.05f);
  CHECK(feature(f, "distal.displacement.magnitude.uniform.max") <= 1.01f * feature(f, path));
  // The elbow flexes and extends: its angle spans a range.
  CHECK(feature(f, "limb.middle_angle.value.uniform.max") -
            feature(f, "limb.middle_angle.value.uniform.min") >
        0.3f);
  MESSAGE("throwing arm: path " << feature(f, path) << " units, peak wrist speed "
                                << feature(f, "distal.velocity.magnitude.uniform.max")
                                << " units/s, max deviation "
                                << feature(f, "distal.path_deviation.value.uniform.max"));
}
