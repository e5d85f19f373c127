// The pair score of the `lma` method (issue 6, "a pair score that carries information"): how
// likely a candidate segment [a, b] of one limb (30 Hz frames, inclusive; a and b speed minima
// of the pruned search) is a motion an animator would cut. Each term is a number per candidate,
// higher = more likely; combine_pair_terms() z-scores each term over the candidates it is given
// and takes a weighted sum (the `lma` method gives it every limb's candidates of a take at once).
// Which terms carry information is measured by the pair AUC (docs/benchmark.md, per source), not assumed.
//
// Terms (the body units are those of body_frame.h; speeds in body units per second):
//   depth            log((peak + e) / (max(s_a, s_b) + e)): the limb is still at both
//                    boundaries and moves in between (s = end-effector speed, peak = its
//                    maximum over [a, b], e = kSpeedEpsilon).
//   single           -(prominence of the deepest interior speed valley) / (peak + e): a candidate
//                    that holds two motions has a deep stop inside; 0 when there is none.
//   posture          -(mean distance of the limb's three joints between frames a and b), body
//                    units: the limb comes back to where it started.
//   effort_change    Effort change points: (C(a) + C(b)) / 2 - max C(m) over the boundary frames
//                    m strictly inside, C(m) = |E_before(m) - E_after(m)|_1 (12 standardised
//                    Effort outputs of the windows just before and after m); 0 inside-term when
//                    no boundary frame lies inside.
//   effort_contrast  (|E(a,b) - E_before(a)|_1 + |E(a,b) - E_after(b)|_1) / 2: the segment's own
//                    Effort (the ensemble mean) differs from what precedes and follows it.
//   label_agreement  the share of the shift classifiers that pick the mean's Effort element
//                    (ensemble_label_agreement), averaged over the factors.
//   deviation        -D(a, b), the paper's signal (Eq. 1), for the ablation.
//   body_depth       depth over the whole body's speed (body_speed: per frame the fastest end
//                    effector of the take's limbs or the pelvis' world speed): an animator cuts
//                    where the whole body pauses, not where one limb does.
//   length           -(ln(L / L0))^2, L the candidate's length and L0 the prior's typical
//                    motion length (a log-normal prior learned from truth: `lma`'s
//                    length_prior_s); after z-scoring only L0 matters. compute_pair_terms()
//                    leaves it 0: it depends on a parameter, so the method fills it
//                    (length_term()).
// A term whose inputs are missing (no Effort windows, no ensemble) is 0 for every candidate.
// The per-candidate maths and the standardisation are the runtime's (runtime/pair_terms.h),
// which the stream segmenter runs too; this header applies them to a take's vectors.
#pragma once

#include <array>
#include <vector>

#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/pair_terms.h"
#include "labanseg/runtime/shift_ensemble.h"

namespace labanseg {


// The Effort of the windows around each boundary frame (LmaLimbAnalysis::boundary_before /
// boundary_after): 12 floats per frame of `frames`, NaN where the window did not fit the take.
struct BoundaryEffort {
  const std::vector<int>* frames = nullptr;  // sorted 30 Hz frames (the pruned candidates)
  const std::vector<float>* before = nullptr;
  const std::vector<float>* after = nullptr;
  // false: a candidate [a, b]'s terms see no frame after b, as the stream's at
  // `effort_after_frames` 0 (issue 20, "decide locally"): C(b) and E_after(b) are unknown, and
  // C(m) of a boundary m <= b counts only when its after-window [m + 1, min(m + window_frames,
  // last_frame)] ends by b.
  bool sees_after_end = true;
  int window_frames = 0;  // W of the after-windows (frames at 30 Hz)
  int last_frame = 0;     // the take's last 30 Hz frame (where after-windows are clipped)
};

// What the terms read for one limb; pointers are not owned and must outlive the call.
struct PairTermInput {
  const std::vector<double>* speed = nullptr;         // end-effector speed per 30 Hz frame
  const std::vector<double>* body_speed = nullptr;    // whole-body speed per frame; null: body_depth is 0
  const std::vector<LimbFrame>* frames = nullptr;     // the limb track (posture)
  const std::vector<CandidateSpan>* candidates = nullptr;
  const EnsembleResult* ensemble = nullptr;  // per candidate; null: Effort terms are 0
  BoundaryEffort boundary_effort;            // null members: the effort_change/contrast terms are 0
};

using PairTerms = std::array<std::vector<double>, kPairTermCount>;

// Every term for every candidate (each vector has one entry per candidate). Throws nothing;
// candidates must lie inside the speed signal and the track.
PairTerms compute_pair_terms(const PairTermInput& input);

// The single terms, for tests and for callers with their own signals.
double depth_term(const std::vector<double>& speed, int a, int b);
// The length term of a candidate [a, b] (30 Hz frames, inclusive) for a prior typical length
// of `typical_s` seconds (> 0).
double length_term(int a, int b, double typical_s);
double single_term(const std::vector<double>& speed, int a, int b);
double posture_term(const std::vector<LimbFrame>& frames, int a, int b);
// C(m) for every boundary frame: |before - after|_1 (NaN when either window is missing).
std::vector<double> effort_change_points(const BoundaryEffort& effort);

// Per term, (value - mean) / std over the candidates (0 when std is 0), times its weight,
// summed. Terms with weight 0 are skipped. One score per candidate.
std::vector<double> combine_pair_terms(const PairTerms& terms, const PairWeights& weights);

// One term's (value - mean) / std over its candidates; every entry 0 when std is 0.
std::vector<double> standardized_term(const std::vector<double>& term);

}  // namespace labanseg
