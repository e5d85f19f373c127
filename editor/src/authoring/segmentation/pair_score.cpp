#include "labanseg/authoring/segmentation/pair_score.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

namespace {

double at(const std::vector<double>& v, int i) { return v[static_cast<std::size_t>(i)]; }

double peak_of(const std::vector<double>& speed, int a, int b) {
  double peak = 0.0;
  for (int f = a; f <= b; ++f) peak = std::max(peak, at(speed, f));
  return peak;
}

float distance(const Vec3f& p, const Vec3f& q) {
  const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double l1_12(const float* x, const float* y) {
  double d = 0.0;
  for (int e = 0; e < kEffortOutputCount; ++e) d += std::abs(double(x[e]) - double(y[e]));
  return d;
}

// Index of `frame` in the sorted boundary frames, or -1.
int boundary_index(const std::vector<int>& frames, int frame) {
  const auto it = std::lower_bound(frames.begin(), frames.end(), frame);
  return it != frames.end() && *it == frame ? static_cast<int>(it - frames.begin()) : -1;
}

}  // namespace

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

double depth_term(const std::vector<double>& speed, int a, int b) {
  const double peak = peak_of(speed, a, b);
  const double floor = std::max(at(speed, a), at(speed, b));
  return std::log((peak + kSpeedEpsilon) / (floor + kSpeedEpsilon));
}

double length_term(int a, int b, double typical_s) {
  const double length_s = (b - a + 1) / 30.0;
  const double r = std::log(length_s / typical_s);
  return -r * r;
}

double single_term(const std::vector<double>& speed, int a, int b) {
  if (b - a < 2) return 0.0;
  // Running maximum from the right, so each interior minimum m sees max(speed[m..b]).
  const std::size_t len = static_cast<std::size_t>(b - a + 1);
  std::vector<double> right(len);
  double run = 0.0;
  for (int f = b; f >= a; --f) {
    run = std::max(run, at(speed, f));
    right[static_cast<std::size_t>(f - a)] = run;
  }
  double left = at(speed, a);
  double worst = 0.0;
  for (int m = a + 1; m < b; ++m) {
    left = std::max(left, at(speed, m));
    const double s = at(speed, m);
    if (s < at(speed, m - 1) && s <= at(speed, m + 1)) {
      const double prominence = std::min(left, right[static_cast<std::size_t>(m - a)]) - s;
      worst = std::max(worst, prominence);
    }
  }
  return -worst / (peak_of(speed, a, b) + kSpeedEpsilon);
}

double posture_term(const std::vector<LimbFrame>& frames, int a, int b) {
  const LimbFrame& p = frames[static_cast<std::size_t>(a)];
  const LimbFrame& q = frames[static_cast<std::size_t>(b)];
  return -(distance(p.proximal, q.proximal) + distance(p.middle, q.middle) +
           distance(p.distal, q.distal)) /
         3.0;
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
    const float* x = effort.before->data() + m * kEffortOutputCount;
    const float* y = effort.after->data() + m * kEffortOutputCount;
    if (std::isfinite(x[0]) && std::isfinite(y[0])) out[m] = l1_12(x, y);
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
        const double ca = change[static_cast<std::size_t>(ia)], cb = change[static_cast<std::size_t>(ib)];
        double across = 0.0;
        int known = 0;
        if (std::isfinite(ca)) across += ca, ++known;
        if (std::isfinite(cb)) across += cb, ++known;
        across = known > 0 ? across / known : 0.0;
        double inside = 0.0;
        for (int m = ia + 1; m < ib; ++m) {
          const double cm = change[static_cast<std::size_t>(m)];
          if (std::isfinite(cm)) inside = std::max(inside, cm);
        }
        term(PairTerm::kEffortChange)[c] = across - inside;
        if (has_ensemble) {
          const float* seg = input.ensemble->mean_outputs.data() + c * kEffortOutputCount;
          const float* before = be.before->data() + static_cast<std::size_t>(ia) * kEffortOutputCount;
          const float* after = be.after->data() + static_cast<std::size_t>(ib) * kEffortOutputCount;
          double contrast = 0.0;
          known = 0;
          if (std::isfinite(before[0])) contrast += l1_12(seg, before), ++known;
          if (std::isfinite(after[0])) contrast += l1_12(seg, after), ++known;
          term(PairTerm::kEffortContrast)[c] = known > 0 ? contrast / known : 0.0;
        }
      }
    }
  }
  return terms;
}

std::vector<double> standardized_term(const std::vector<double>& term) {
  const std::size_t n = term.size();
  std::vector<double> z(n, 0.0);
  if (n == 0) return z;
  double mean = 0.0;
  for (double v : term) mean += v;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (double v : term) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / static_cast<double>(n));
  if (!(sd > 1e-12)) return z;
  for (std::size_t c = 0; c < n; ++c) z[c] = (term[c] - mean) / sd;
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
