#include "labanseg/runtime/pair_terms.h"

namespace labanseg {

const char* pair_term_name(PairTerm term) {
  switch (term) {
    case PairTerm::kDepth: return "depth";
    case PairTerm::kSingle: return "single";
    case PairTerm::kPosture: return "posture";
    case PairTerm::kEffortChange: return "effort_change";
    case PairTerm::kEffortContrast: return "effort_contrast";
    case PairTerm::kLabelAgreement: return "label_agreement";
    case PairTerm::kDeviation: return "deviation";
    case PairTerm::kBodyDepth: return "body_depth";
    case PairTerm::kLength: return "length";
    case PairTerm::kCount: break;
  }
  return "unknown";
}

PairWeights default_pair_weights() {
  PairWeights w{};
  w[static_cast<std::size_t>(PairTerm::kDepth)] = -0.18;
  w[static_cast<std::size_t>(PairTerm::kSingle)] = -0.03;
  w[static_cast<std::size_t>(PairTerm::kPosture)] = 1.11;
  w[static_cast<std::size_t>(PairTerm::kEffortChange)] = 0.23;
  w[static_cast<std::size_t>(PairTerm::kEffortContrast)] = 0.62;
  w[static_cast<std::size_t>(PairTerm::kLabelAgreement)] = 0.04;
  w[static_cast<std::size_t>(PairTerm::kDeviation)] = -0.35;
  w[static_cast<std::size_t>(PairTerm::kBodyDepth)] = 0.4;
  return w;
}

}  // namespace labanseg
