#include "labanseg/authoring/segmentation/pair_score.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

namespace {

// Index of `frame` in the sorted boundary frames, or -1.
int boundary_index(const std::vector<int>& frames, int frame) {
  const auto it = std::lower_bound(frames.begin(), frames.end(), frame);
  return it != frames.end() && *it == frame ? static_cast<int>(it - frames.begin()) : -1;
}

auto reader(const std::vector<double>& v) {
  return [&v](int f) { return v[static_cast<std::size_t>(f)]; };
}

}  // namespace

double depth_term(const std::vector<double>& speed, int a, int b) { return depth_term_of(reader(speed), a, b); }

double length_term(int a, int b, double typical_s) { return length_term_of(a, b, typical_s); }

double single_term(const std::vector<double>& speed, int a, int b) { return single_term_of(reader(speed), a, b); }

double posture_term(const std::vector<LimbFrame>& frames, int a, int b) {
  return posture_term_of(frames[static_cast<std::size_t>(a)], frames[static_cast<std::size_t>(b)]);
}

std::vector<double> effort_change_points(const BoundaryEffort& effort) {
  std::vector<double> out;
  if (effort.frames == nullptr || effort.before == nullptr || effort.after == nullptr) return out;
  const std::size_t n = effort.frames->size();
  out.assign(n, std::nan(""));
  if (effort.before->size() < n * kEffortOutputCount || effort.after->size() < n * kEffortOutputCount) {
    return out;
  }
  for (std::size_t m = 0; m < n; ++m) {
    out[m] = effort_change_point(effort.before->data() + m * kEffortOutputCount,
                                 effort.after->data() + m * kEffortOutputCount);
  }
  return out;
}

PairTerms compute_pair_terms(const PairTermInput& input) {
  PairTerms terms;
  const std::size_t n = input.candidates == nullptr ? 0 : input.candidates->size();
  for (std::vector<double>& t : terms) t.assign(n, 0.0);
  if (n == 0) return terms;
  const std::vector<CandidateSpan>& cands = *input.candidates;
  const bool has_ensemble = input.ensemble != nullptr && input.ensemble->deviation.size() == n;
  const BoundaryEffort& be = input.boundary_effort;
  const std::vector<double> change = effort_change_points(be);
  const bool has_windows = !change.empty();
  std::array<float, kEffortOutputCount> unseen;  // an Effort window not (yet) seen
  unseen.fill(std::nanf(""));
  auto term = [&](PairTerm t) -> std::vector<double>& { return terms[static_cast<std::size_t>(t)]; };
  for (std::size_t c = 0; c < n; ++c) {
    const int a = cands[c].first, b = cands[c].last;
    if (input.speed != nullptr) {
      term(PairTerm::kDepth)[c] = depth_term(*input.speed, a, b);
      term(PairTerm::kSingle)[c] = single_term(*input.speed, a, b);
    }
    if (input.frames != nullptr) term(PairTerm::kPosture)[c] = posture_term(*input.frames, a, b);
    if (input.body_speed != nullptr) term(PairTerm::kBodyDepth)[c] = depth_term(*input.body_speed, a, b);
    if (has_ensemble) {
      term(PairTerm::kDeviation)[c] = -double(input.ensemble->deviation[c]);
      if (input.ensemble->label_agreement.size() == n) {
        term(PairTerm::kLabelAgreement)[c] = double(input.ensemble->label_agreement[c]);
      }
    }
    if (has_windows) {
      const std::vector<int>& frames = *be.frames;
      const int ia = boundary_index(frames, a), ib = boundary_index(frames, b);
      if (ia >= 0 && ib > ia) {
        // C(m) as this candidate sees it (NaN when its after-window ends past b and b's
        // after is not to be seen).
        auto seen_change = [&](int m) {
          const double cm = change[static_cast<std::size_t>(m)];
          if (be.sees_after_end) return cm;
          const int after_last = std::min(be.last_frame, frames[static_cast<std::size_t>(m)] + be.window_frames);
          return after_last <= b ? cm : std::nan("");
        };
        double inside = 0.0;
        for (int m = ia + 1; m < ib; ++m) {
          const double cm = seen_change(m);
          if (std::isfinite(cm)) inside = std::max(inside, cm);
        }
        term(PairTerm::kEffortChange)[c] = effort_change_term_of(seen_change(ia), seen_change(ib), inside);
        if (has_ensemble) {
          const float* seg = input.ensemble->mean_outputs.data() + c * kEffortOutputCount;
          const float* before = be.before->data() + static_cast<std::size_t>(ia) * kEffortOutputCount;
          const float* after = be.sees_after_end ? be.after->data() + static_cast<std::size_t>(ib) * kEffortOutputCount
                                                 : unseen.data();
          term(PairTerm::kEffortContrast)[c] = effort_contrast_term_of(seg, before, after);
        }
      }
    }
  }
  return terms;
}

std::vector<double> standardized_term(const std::vector<double>& term) {
  // One term's moments (the runtime's PairTermMoments, as the stream standardises).
  PairTermMoments moments;
  double row[kPairTermCount] = {};
  for (double v : term) {
    row[0] = v;
    moments.add(row);
  }
  std::vector<double> z(term.size(), 0.0);
  for (std::size_t c = 0; c < term.size(); ++c) z[c] = moments.z(0, term[c]);
  return z;
}

std::vector<double> combine_pair_terms(const PairTerms& terms, const PairWeights& weights) {
  const std::size_t n = terms[0].size();
  std::vector<double> score(n, 0.0);
  for (std::size_t t = 0; t < terms.size(); ++t) {
    if (weights[t] == 0.0 || terms[t].size() != n || n == 0) continue;
    const std::vector<double> z = standardized_term(terms[t]);
    for (std::size_t c = 0; c < n; ++c) score[c] += weights[t] * z[c];
  }
  return score;
}

}  // namespace labanseg
