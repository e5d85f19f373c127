// The LMA methods: PerLimbMethods whose per-limb work is analyse_limb_lma().
#include <memory>

#include "labanseg/authoring/input_error.h"
#include "labanseg/authoring/lma_segmenter.h"
#include "lma_methods.h"
#include "per_limb_method.h"

namespace labanseg {
namespace {

class LmaMethod : public PerLimbMethod {
 public:
  LmaMethod(std::string name, std::string description)
      : name_(std::move(name)), description_(std::move(description)) {}

  std::string name() const override { return name_; }
  std::string description() const override { return description_; }

 protected:
  std::vector<ParamSpec> limb_params() const override {
    ParamSpec search{"dense", 0.0, 0.0, 1.0, 1.0, "0|1",
                     "0 = pruned search over end-effector speed minima [4.2], 1 = every segment 20-100 frames"};
    search.tuned = false;
    return {
        search,
        {"sigma_frames", 2.0, 0.0, 15.0, 1.0, "frames at 30 Hz", "Gaussian smoothing of the start/end scores"},
        {"rise_threshold", 0.0, 0.0, 2.0, 0.02, "deviation (L1 of 12 outputs)",
         "keep a score minimum only when the score rises by more than this after it"},
        {"pruned_speed_threshold", 1.5, 0.1, 10.0, 0.5, "body units/s",
         "pruned search: speed minima of the end effector below this are candidate boundaries"},
    };
  }

  std::vector<Segment> segment_limb(const LimbInput& limb, const MethodParams& params) const override {
    return analyse(limb, params).segments;
  }

  std::vector<ScoredPair> candidate_pairs_limb(const LimbInput& limb, const MethodParams& params) const override {
    const LmaLimbAnalysis a = analyse(limb, params);
    std::vector<ScoredPair> pairs;
    pairs.reserve(a.candidates.size());
    for (std::size_t c = 0; c < a.candidates.size(); ++c) {
      // Low deviation = agreement = more likely a segment.
      pairs.push_back(ScoredPair{a.candidates[c].first, a.candidates[c].last, -a.ensemble.deviation[c]});
    }
    return pairs;
  }

 private:
  LmaLimbAnalysis analyse(const LimbInput& limb, const MethodParams& params) const {
    if (limb.input == nullptr || limb.input->effort_model == nullptr) {
      throw InputError("method " + name_ + " needs an Effort model (--model FILE)");
    }
    return analyse_limb_lma(*limb.input->effort_model, limb.frames, limb.limb,
                            lma_options(params, limb.input->threads));
  }

  std::string name_, description_;
};

}  // namespace

LmaOptions lma_options(const MethodParams& params, int threads) {
  LmaOptions o;
  o.search = param(params, "dense") >= 0.5 ? SearchMode::kDense : SearchMode::kPruned;
  o.boundaries.sigma_frames = static_cast<float>(param(params, "sigma_frames"));
  o.boundaries.rise_threshold = static_cast<float>(param(params, "rise_threshold"));
  o.pruned_speed_threshold = param(params, "pruned_speed_threshold");
  o.threads = threads < 1 ? 1 : threads;
  return o;
}

std::unique_ptr<SegmentationMethod> make_lma_paper_method() {
  return std::make_unique<LmaMethod>(
      "lma-paper", "Bouchard & Badler 2015: shift-ensemble deviation over both arms, row/column minima, arms merged");
}

std::unique_ptr<SegmentationMethod> make_lma_method() {
  return std::make_unique<LmaMethod>(
      "lma", "labanseg default: the paper's LMA pipeline with standardised Effort (improvements: docs/quality.md)");
}

}  // namespace labanseg
