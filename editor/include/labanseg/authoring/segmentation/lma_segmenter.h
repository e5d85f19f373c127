// The paper's LMA segmentation of one limb (paper 4.2; DESIGN.md method steps 8-10): the shift
// ensemble's deviation over candidate segments, the start/end scores, their minima and the
// segments. Everything the heatmap picture and the editor show comes from here.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <vector>

#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/pair_score.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/boundary_detector.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/segment_band.h"
#include "labanseg/runtime/shift_ensemble.h"

namespace labanseg {

enum class SearchMode { kPruned, kDense };

struct LmaOptions {
  SearchMode search = SearchMode::kPruned;
  BoundaryParams boundaries;               // sigma (30 Hz frames) and rise threshold (deviation units)
  // Pruned search: frames where the end effector's speed is a local minimum below this
  // (body units per second) are the candidate boundaries [4.2].
  double pruned_speed_threshold = 1.5;
  // When > 0 the threshold is calibrated on the take instead: this fraction of the limb's
  // 95th-percentile end-effector speed over the take (limb_speed_scale()), so that a take
  // captured at another scale, rate or vigour gets the same share of its pauses as boundaries
  // (issue 19: absolute thresholds fitted to one take did not transfer).
  double pruned_speed_fraction = 0.0;
  double speed_sigma_s = 0.05;             // smoothing of that speed before taking minima
  EnsembleStandardization standardization = EnsembleStandardization::kModelDefault;
  // Pruned search only: when > 0, the Effort of the windows [m - W, m - 1] and [m + 1, m + W]
  // (W = this many 30 Hz frames, clipped to the take) around every candidate frame m is
  // evaluated too (LmaLimbAnalysis::boundary_before/after; the `lma` pair score's Effort
  // change points). 0 (the paper's pipeline) skips it.
  int effort_window_frames = 0;
  // Longest candidate segment, 30 Hz frames (the paper's 100 = 3.33 s [4.2]). The `lma` method
  // reads longer ones too (its `max_length_s`): many motions an animator cuts are longer.
  int max_segment_frames = kMaxSegmentFrames;
  // Long gaps of the take (track_gaps.h: gap_spans(long_gaps(tracks))), 30 Hz frames,
  // inclusive: a candidate with a frame inside one is never evaluated, so no segment spans a
  // gap; in the pruned search the frames just before and after each gap are candidate
  // boundaries too. Empty (the default): every frame is usable.
  std::vector<CandidateSpan> gaps;
  int threads = 1;
  // Raw range features kept from earlier analyses of the same limb track (shift_ensemble.h):
  // only ranges it does not hold are computed. nullptr: all are. Same results either way.
  RangeFeatureCache* feature_cache = nullptr;
  // The limb track's feature bank, prepared (pad_frames >= the model's max_shift) for exactly
  // these frames and kept by a caller that analyses the track repeatedly. nullptr: prepared here.
  const FeatureBank* feature_bank = nullptr;
  // When given and it becomes true, the analysis stops within a block of candidates and
  // throws LmaCancelled (idle-time analyses that the next request must not wait for).
  const std::atomic<bool>* cancel = nullptr;
};

// Thrown by analyse_limb_lma() when LmaOptions::cancel became true: the analysis is incomplete.
struct LmaCancelled : std::exception {
  const char* what() const noexcept override { return "analysis cancelled"; }
};

struct LmaLimbAnalysis {
  Limb limb = Limb::kRightArm;
  SegmentBand band;                       // deviation D(a, b); NaN where not evaluated
  std::vector<float> start_score, end_score;      // row / column means (NaN where none)
  std::vector<float> start_smooth, end_smooth;    // after the Gaussian
  std::vector<int> start_minima, end_minima;      // kept boundaries (30 Hz frames)
  std::vector<int> candidate_frames;      // pruned search: the speed minima; dense: empty
  std::vector<CandidateSpan> candidates;  // every evaluated segment
  EnsembleResult ensemble;                // per candidate: deviation, mean and unshifted outputs
  std::vector<Segment> segments;          // this limb's segments with Effort and confidence
  // With LmaOptions::effort_window_frames > 0: 12 ensemble-mean Effort outputs per entry of
  // candidate_frames for the window before / after it; NaN where the clipped window is shorter
  // than half of W or than 2 s + 2 frames (take ends). Empty otherwise.
  std::vector<float> boundary_before, boundary_after;
};

// Analyses one limb track (30 Hz, body frame, as limb_frames() gives). Throws InputError when
// the track is shorter than the shortest segment, the model does not fit the feature bank, or
// the ensemble refuses its input; LmaCancelled when options.cancel became true.
LmaLimbAnalysis analyse_limb_lma(const EffortModel& model, const std::vector<LimbFrame>& frames,
                                 Limb limb, const LmaOptions& options);

// Prepares `bank` for a limb track with the padding the model's shifts need (what
// LmaOptions::feature_bank must hold). Throws InputError when the track cannot be used.
void prepare_limb_bank(const EffortModel& model, const std::vector<LimbFrame>& frames, FeatureBank& bank);

// The pruned search's candidate boundaries of a limb track: the end effector's speed minima
// below options.pruned_speed_threshold, the first and last frames, the frames beside each of
// options.gaps (none inside one). Sorted, distinct.
std::vector<int> pruned_boundaries(const std::vector<LimbFrame>& frames, const LmaOptions& options);

// The 95th percentile of `speed` (0 for an empty signal): the scale calibrated thresholds are
// fractions of.
double limb_speed_scale(const std::vector<double>& speed);

// The pruned search's speed threshold for a limb whose speed is `speed` (body units/s):
// options.pruned_speed_threshold, or the calibrated one when options.pruned_speed_fraction > 0.
double pruned_threshold(const std::vector<double>& speed, const LmaOptions& options);

// Fills options.feature_cache with the raw range features the pruned analysis of this track
// with these options would read (candidates and Effort windows), without running the nets:
// the editor calls it in idle time with the threshold a slider may reach next, so that the
// analysis there reads its rows instead of computing them. Returns how many ranges it
// computed (0 without a cache or in a dense search); stops early when `cancel` becomes true.
// Throws InputError as analyse_limb_lma() does.
std::size_t warm_limb_lma(const EffortModel& model, const std::vector<LimbFrame>& frames, const LmaOptions& options,
                          const std::atomic<bool>* cancel = nullptr);

// The options an LMA method's parameters (dense, sigma_frames, rise_threshold,
// pruned_speed_threshold; see `labanseg segment --method lma-paper`) stand for.
LmaOptions lma_options(const MethodParams& params, int threads);

// The behaviours `lma` keeps whole (behaviour_unexplained), by default: the settings its
// parameters were tuned and benchmarked with (docs/benchmark.md), kernel 2.5 s, window 1.5 s,
// type scale 1, one cut for the take, refinement 2 s, the behaviour grid's choice on the Bandai
// chains alone. BehaviourOptions' defaults moved when PERFORM run chains joined the grid
// (docs/behaviours.md); with them `lma` did worse held out (docs/benchmark.md, row
// lma_regridded_behaviours: mean 0.07 -> -0.00, cmu86 0.00 -> -0.31), so it keeps these (they
// moved again with the style-run chains; see the row lma_styled_behaviours).
BehaviourOptions lma_behaviour_options();
// The same at lma's parameters behaviour_kernel_s, behaviour_window_s, behaviour_type_scale,
// behaviour_pair_floor and behaviour_refine_s (resolved: every lma parameter present).
BehaviourOptions lma_behaviour_options(const MethodParams& params);

// The `lma` method's per-limb analyses for the heatmap picture (method_lma.cpp): the pruned
// search of every selected limb with its band holding the pair score (pair_score.h) rescaled
// to [0, 1], 0 = the best-scored candidate (dark), the start/end curves of that band, and the
// limb's chosen segments as its minima. `segments` (when given) receives the method's final
// segments. Throws InputError as SegmentationMethod::segment() does.
std::vector<LmaLimbAnalysis> lma_scored_analyses(const SegmentationInput& input, const MethodParams& params,
                                                 std::vector<Segment>* segments = nullptr);

// Every candidate pair `lma` scores on the take with `params`, with each pair-score term
// standardised over the take's candidates as the score combines them (every term, whatever its
// weight in `params`), for learning the weights from truth (pair_weight_learning.h).
struct PairSample {
  int start_frame30 = 0;  // inclusive
  int end_frame30 = 0;
  bool eligible = true;  // passes the decoder's activity gate (min_peak_speed / min_peak_fraction)
  std::array<double, kPairTermCount> z{};  // by PairTerm
};
std::vector<PairSample> lma_pair_samples(const SegmentationInput& input, const MethodParams& params);

// The mean and spread of every pair term over the candidates `lma` scores on the take with
// `params` (what its z-scores standardise with; the stream segmenter's StreamOptions::term_prior).
PairTermMoments lma_term_moments(const SegmentationInput& input, const MethodParams& params);

// For `lma` on a take segmented repeatedly (input.repeated): fills each selected limb's range
// cache (warm_limb_lma) for an analysis with `params`, so that segmenting with them later
// reads the rows. Returns the ranges computed; stops early when `cancel` becomes true.
std::size_t warm_lma_range_features(const SegmentationInput& input, const MethodParams& params,
                                    const std::atomic<bool>* cancel = nullptr);

// For `lma` in the pruned search on a take segmented repeatedly (input.repeated): the limb
// analyses for the speed thresholds within `reach` (body units/s) of params' at which a
// limb's boundaries change go into the method's cache, so that segmenting at any threshold
// there only decodes; at most kSpeculatedPerLimb a limb, half up and half down, the nearest
// changes of every limb first. An editor runs it in idle time after a job (~20 ms an analysis
// on CMU 86_01 here). Returns the analyses computed; stops when `cancel` becomes true.
constexpr std::size_t kSpeculatedPerLimb = 16;
std::size_t speculate_lma_analyses(const SegmentationInput& input, const MethodParams& params, double reach,
                                   const std::atomic<bool>* cancel = nullptr);

// Confidence of a segment with deviation `d` among all evaluated candidates: the share of
// candidates whose deviation is higher (1 = the most agreed-on candidate of the take).
double deviation_confidence(const std::vector<float>& sorted_deviations, float d);

}  // namespace labanseg
