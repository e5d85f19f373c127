// The LMA segmentation on a model with random weights and real shapes: the maths (Eq. 1-2)
// against a plain reference, dense vs pruned, thread-count independence, bad input.
#include "labanseg/authoring/segmentation/lma_segmenter.h"

#include <doctest/doctest.h>

#include <cmath>

#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "test_data.h"

using namespace labanseg;

namespace {

SyntheticModelShape small_shape(EffortStandardization standardization) {
  SyntheticModelShape shape;
  shape.inputs = {12, 10, 9, 8};
  shape.hidden = {3, 2, 4, 3};
  shape.max_shift = 2;
  shape.standardization = standardization;
  return shape;
}

std::vector<LimbFrame> sample_arm(int max_frames) {
  const Take take = load_take(test::source_path("assets/takes/sample.bvh"));
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  std::vector<LimbFrame> frames = limb_frames(tracks, Limb::kRightArm);
  if (static_cast<int>(frames.size()) > max_frames) frames.resize(static_cast<std::size_t>(max_frames));
  return frames;
}

// Eq. 1-2 written out: every classifier reads its own shifted range, one at a time.
void reference_deviation(const EffortModel& model, const FeatureBank& bank, const EffortStandardizer& z,
                         CandidateSpan c, float& deviation, std::vector<float>& mean) {
  const int s = model.max_shift();
  const int u = model.input_count();
  std::vector<int> idx(model.input_features().begin(), model.input_features().end());
  std::vector<float> x(static_cast<std::size_t>(u)), scratch(model.scratch_size(1));
  std::vector<std::vector<float>> outputs;
  for (int i = -s; i <= s; ++i) {
    for (int j = -s; j <= s; ++j) {
      REQUIRE(bank.evaluate_selected(c.first + i, c.last + j, Span<const int>(idx.data(), idx.size()), Span<float>(x)) == Status::kOk);
      REQUIRE(z.apply(Span<float>(x), 1) == Status::kOk);
      std::vector<float> out(12);
      REQUIRE(model.evaluate(effort_shift_index(i, j, s), Span<const float>(x), Span<float>(out), Span<float>(scratch)) == Status::kOk);
      outputs.push_back(out);
    }
  }
  mean.assign(12, 0.f);
  for (const auto& o : outputs) for (int e = 0; e < 12; ++e) mean[static_cast<std::size_t>(e)] += o[static_cast<std::size_t>(e)] / static_cast<float>(outputs.size());
  double d = 0.0;
  for (const auto& o : outputs) for (int e = 0; e < 12; ++e) d += std::abs(mean[static_cast<std::size_t>(e)] - o[static_cast<std::size_t>(e)]);
  deviation = static_cast<float>(d / static_cast<double>(outputs.size()));
}

}  // namespace

TEST_CASE("the batched shift ensemble equals Eq. 1-2 evaluated classifier by classifier") {
  const EffortModel model = load_synthetic_effort_model(small_shape(EffortStandardization::kPerGroup));
  const std::vector<LimbFrame> frames = sample_arm(240);
  FeatureBank bank;
  REQUIRE(bank.prepare(Span<const LimbFrame>(frames.data(), frames.size()), model.max_shift()) == Status::kOk);
  const std::vector<CandidateSpan> candidates = {{0, 19}, {5, 60}, {100, 199}, {150, 239}, {30, 49}};
  EnsembleOptions options;
  options.chunk_candidates = 2;  // several chunks
  EnsembleResult result;
  REQUIRE(evaluate_shift_ensemble(model, bank, Span<const CandidateSpan>(candidates.data(), candidates.size()), options, result) == Status::kOk);
  EffortStandardizer z;
  REQUIRE(candidate_standardizer(model, bank, Span<const CandidateSpan>(candidates.data(), candidates.size()), z) == Status::kOk);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    float d = 0.f;
    std::vector<float> mean;
    reference_deviation(model, bank, z, candidates[c], d, mean);
    CHECK(result.deviation[c] == doctest::Approx(d).epsilon(1e-4));
    for (int e = 0; e < 12; ++e) {
      CHECK(result.mean_outputs[c * 12 + static_cast<std::size_t>(e)] == doctest::Approx(mean[static_cast<std::size_t>(e)]).epsilon(1e-4));
    }
    CHECK(std::isfinite(result.deviation[c]));
  }
  // A candidate whose shifted ranges reach beyond the padding is refused.
  const std::vector<CandidateSpan> outside = {{-3, 30}};
  CHECK(evaluate_shift_ensemble(model, bank, Span<const CandidateSpan>(outside.data(), 1), options, result) ==
        Status::kInvalidArgument);
}

TEST_CASE("dense and pruned search agree where both evaluate; threads do not change results") {
  const EffortModel model = load_synthetic_effort_model(small_shape(EffortStandardization::kTrainingSet));
  const std::vector<LimbFrame> frames = sample_arm(300);
  LmaOptions options;
  options.search = SearchMode::kPruned;
  const LmaLimbAnalysis pruned = analyse_limb_lma(model, frames, Limb::kRightArm, options);
  options.search = SearchMode::kDense;
  const LmaLimbAnalysis dense1 = analyse_limb_lma(model, frames, Limb::kRightArm, options);
  options.threads = 2;
  const LmaLimbAnalysis dense2 = analyse_limb_lma(model, frames, Limb::kRightArm, options);
  REQUIRE_FALSE(pruned.candidates.empty());
  CHECK(dense1.candidates.size() == static_cast<std::size_t>(SegmentBand(300).candidate_count()));
  // With training-set standardisation the deviation of a segment does not depend on which
  // other candidates are evaluated: pruned values must equal the dense ones exactly.
  for (const CandidateSpan& c : pruned.candidates) {
    CHECK(pruned.band.at(c.first, c.last) == doctest::Approx(dense1.band.at(c.first, c.last)).epsilon(1e-6));
  }
  CHECK(dense1.ensemble.deviation == dense2.ensemble.deviation);
  CHECK(dense1.segments.size() == dense2.segments.size());
  for (const Segment& s : dense1.segments) {
    CHECK(s.confidence >= 0.0);
    CHECK(s.confidence <= 1.0);
    CHECK(s.end_frame30 - s.start_frame30 + 1 >= kMinSegmentFrames);
    CHECK(s.end_frame30 - s.start_frame30 + 1 <= kMaxSegmentFrames);
    for (float v : s.effort) CHECK(std::isfinite(v));
  }
}

TEST_CASE("a take shorter than the shortest segment is a clear error") {
  const EffortModel model = load_synthetic_effort_model(small_shape(EffortStandardization::kPerGroup));
  const std::vector<LimbFrame> frames = sample_arm(15);
  CHECK_THROWS_WITH_AS(analyse_limb_lma(model, frames, Limb::kRightArm, LmaOptions{}),
                       doctest::Contains("needs at least 20"), InputError);
}
