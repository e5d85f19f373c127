// The LMA methods: PerLimbMethods whose per-limb work is analyse_limb_lma().
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/activity_change.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/interval_decoder.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "labanseg/authoring/segmentation/pair_score.h"
#include "labanseg/authoring/segmentation/segment_merge.h"
#include "labanseg/authoring/segmentation/track_gaps.h"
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
        {"sigma_frames", 5.0, 0.0, 15.0, 1.0, "frames at 30 Hz", "Gaussian smoothing of the start/end scores"},
        {"rise_threshold", 0.08, 0.0, 2.0, 0.02, "deviation (L1 of 12 outputs)",
         "keep a score minimum only when the score rises by more than this after it"},
        {"pruned_speed_threshold", 0.1, 0.1, 10.0, 0.5, "body units/s",
         "pruned search: speed minima of the end effector below this are candidate boundaries"},
    };
  }
  double merge_threshold_default() const override { return 0.5; }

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
    LmaOptions options = lma_options(params, limb.input->threads);
    if (limb.input->tracks != nullptr) options.gaps = gap_spans(long_gaps(*limb.input->tracks));
    return analyse_limb_lma(*limb.input->effort_model, limb.frames, limb.limb, options);
  }

  std::string name_, description_;
};


// `lma`: the paper's pruned search and shift ensemble per limb, scored by the pair score
// (pair_score.h) instead of the raw deviation, decoded globally over all limbs (interval
// scheduling) or, for the ablation, by the paper's row/column minima over the score band.
class ScoredLmaMethod : public SegmentationMethod {
 public:
  std::string name() const override { return "lma"; }
  std::string description() const override {
    return "labanseg default: the paper's shift ensemble and pruned search over arms and legs, a "
           "pair score of speed-minimum depth and Effort change points, global interval decoder "
           "(docs/benchmark.md)";
  }

  std::vector<ParamSpec> params() const override {
    std::vector<ParamSpec> specs;
    // A structural choice or an ablated option: the tuner leaves it as given unless freed.
    auto held_fixed = [&specs](ParamSpec spec) {
      spec.tuned = false;
      specs.push_back(std::move(spec));
    };
    held_fixed({"dense", 0.0, 0.0, 1.0, 1.0, "0|1",
                "0 = pruned search over end-effector speed minima [4.2], 1 = every segment 20-100 frames"});
    specs.push_back({"pruned_speed_threshold", 0.5, 0.1, 10.0, 0.5, "body units/s",
                     "pruned search: speed minima of the end effector below this are candidate boundaries"});
    specs.push_back({"pruned_speed_fraction", 0.0, 0.0, 1.0, 0.05, "of the limb's 95th-percentile speed",
                     "when > 0: the pruned search's threshold calibrated on the take, this fraction of the limb's "
                     "95th-percentile speed (pruned_speed_threshold is then unused)"});
    // Learned from truth, not tuned: docs/benchmark.py sets it per fold to the geometric mean
    // length of the tuning sources' truth spans.
    held_fixed({"length_prior_s", 1.5, 0.3, 10.0, 0.25, "s",
                "typical motion length of the length term's log-normal prior (w_length; learned from truth)"});
    for (int t = 0; t < kPairTermCount; ++t) {
      const PairTerm term = static_cast<PairTerm>(t);
      ParamSpec w{std::string("w_") + pair_term_name(term), default_weight(term), -4.0, 4.0, 0.5,
                  "weight of a z-score", std::string("pair score: weight of the ") + pair_term_name(term) +
                                             " term (pair_score.h); 0 = off"};
      w.tuned = term == PairTerm::kLength;  // the new term's weight is the tuner's to find
      specs.push_back(w);
    }
    held_fixed({"effort_window_frames", 20.0, 0.0, 60.0, 5.0, "frames at 30 Hz",
                "Effort windows before/after each candidate boundary (effort_change, effort_contrast); 0 = off"});
    held_fixed({"decoder", 1.0, 0.0, 1.0, 1.0, "0|1",
                "0 = the paper's row/column minima over the score band, per limb, limbs merged; "
                "1 = best non-overlapping set of pairs over all limbs (weighted interval scheduling)"});
    specs.push_back({"select_threshold", 0.0, -3.0, 4.0, 0.5, "score units (sum of weighted z-scores)",
                     "decoder 1: a pair is worth its score minus this; only pairs above it can be chosen"});
    // Issue 20's ablation: offline deciding as locally as the stream (docs/benchmark.md).
    held_fixed({"decoder_commit_frames", -1.0, -1.0, 100.0, 1.0, "frames at 30 Hz",
                "decoder 1: when >= 0, commit as the stream does, frame by frame, the chosen motions ending this "
                "many frames before the latest end seen, never revised; -1 = the whole take's optimum"});
    held_fixed({"effort_after_end", 1.0, 0.0, 1.0, 1.0, "0|1",
                "1 = a candidate's Effort terms see the window after its end; 0 = they see no frame after it, as "
                "the stream at its default effort_after_frames 0"});
    // Default chosen on the throwing chain of an earlier report (issue 6): the smallest gate
    // at which its similarity stops improving (0 -> -3.5, 1 -> -1.0, 2, 3, 4 -> 0.0).
    // Held fixed while tuning (as the limb count is) so that the benchmark can ablate it.
    held_fixed({"min_peak_speed", 2.0, 0.0, 10.0, 0.5, "body units/s",
                "decoder 1: a pair is eligible only when its limb's end effector reaches this speed inside it "
                "(0 = off); keeps still limbs (legs during arm gestures) from proposing motions"});
    specs.push_back({"min_peak_fraction", 0.0, 0.0, 1.0, 0.05, "of the body's 95th-percentile speed",
                     "decoder 1: when > 0, a pair is eligible only when its limb's end effector reaches this fraction of "
                     "the fastest limb's 95th-percentile speed over the take (the gate calibrated on the take)"});
    specs.push_back({"sigma_frames", 2.0, 0.0, 15.0, 1.0, "frames at 30 Hz",
                     "decoder 0: Gaussian smoothing of the start/end scores"});
    specs.push_back({"rise_threshold", 0.0, 0.0, 2.0, 0.1, "score units",
                     "decoder 0: keep a score minimum only when the score rises by more than this after it"});
    // Held fixed while tuning; docs/benchmark.md ablates longer candidates with a length prior.
    held_fixed({"max_length_s", kMaxSegmentFrames / 30.0, 1.0, 10.0, 0.5, "s",
                "longest candidate segment (the paper's 3.33 s); longer ones cost quadratically more pairs"});
    held_fixed({"limbs", 4.0, 2.0, 4.0, 2.0, "limbs",
                "2 = both arms (the paper's adjustment), 4 = arms and legs (whole body)"});
    held_fixed({"arm", 0.0, 0.0, 2.0, 1.0, "0|1|2", "0 = both arms, 1 = right arm only, 2 = left arm only"});
    specs.push_back({"merge_threshold_s", 0.3, 0.0, 1.5, 0.1, "s",
                     "decoder 0: segments of two limbs whose both boundaries are this close become their average"});
    // Not tuned unless a run frees them (tune --free): docs/benchmark.md ablates them.
    held_fixed({"behaviour_fraction", 0.0, 0.0, 1.0, 0.1, "of the take's largest novelty",
                "decoder 1: when > 0, the stretches between the take's activity changes (novelty peaks at or "
                "above this fraction, activity_change.h) are candidates too, one motion whatever their length"});
    held_fixed({"behaviour_score", 1.0, -2.0, 6.0, 0.5, "score units (as the pair score)",
                "decoder 1: a behaviour candidate's score when its ends stand out fully (scaled by how "
                "much the weaker end's novelty peak exceeds any peak inside it)"});
    held_fixed({"behaviour_motions", -1.0, -1.0, 3.0, 1.0, "motions",
                "when >= 0: a behaviour of the take (behaviours.h) in which the decoder chose at most "
                "this many motions is itself one motion and replaces them (a repeated or long "
                "activity, a wave or a bow, kept whole); -1 = off"});
    // The default is the benchmark's tuning on all sources (docs/benchmark.md, row
    // lma_unexplained_behaviours); tuned only when freed, as the other behaviour options.
    held_fixed({"behaviour_unexplained", 0.4, 0.0, 1.0, 0.1, "of the behaviour's active frames",
                "when > 0: a behaviour of the take whose active frames (some limb faster than "
                "pruned_speed_threshold, the absolute one) lie outside the decoder's motions for at least this share "
                "is itself one motion and replaces them (what the motions leave unexplained is "
                "still the activity); 0 = off"});
    // The default is the benchmark's tuning on all sources (row lma_trimmed_behaviours, kept).
    held_fixed({"behaviour_trim_s", 0.25, 0.0, 1.5, 0.25, "s",
                "a behaviour kept whole is one motion less this much at each end where it meets another "
                "behaviour (one activity gives way to the next over a transition that belongs to neither "
                "motion); 0 = the behaviour's own span"});
    held_fixed({"behaviour_min_peak_speed", -1.0, -1.0, 4.0, 0.25, "body units/s",
                "when >= 0: a behaviour is kept whole only when its fastest limb reaches this speed "
                "somewhere in it (a slow style's whole bow or wave need not reach a short motion's "
                "peak); -1 = the decoder's activity gate (min_peak_speed)"});
    // The behaviours lma keeps whole (behaviours.h); the defaults are lma_behaviour_options()'s.
    const BehaviourOptions b = lma_behaviour_options();
    held_fixed({"behaviour_kernel_s", b.half_width_frames / 30.0, 0.5, 4.0, 0.5, "s",
                "the behaviours lma keeps whole: the novelty kernel's half-width (how long an activity "
                "must last on each side of a change for the change to stand out)"});
    held_fixed({"behaviour_window_s", b.activity_window_frames / 30.0, 0.5, 3.0, 0.5, "s",
                "the behaviours lma keeps whole: the activity window (what the body repeats around a frame) "
                "their novelty and types compare"});
    held_fixed({"behaviour_type_scale", b.type_scale, 0.5, 3.0, 0.25, "times an activity's own repetition distance",
                "the behaviours lma keeps whole: neighbouring stretches closer than this are one behaviour"});
    held_fixed({"behaviour_pair_floor", b.pair_scale_floor ? 1.0 : 0.0, 0.0, 1.0, 1.0, "on/off",
                "the behaviours lma keeps whole: 1 = a pair of stretches' cut is at least the type scale "
                "times the tighter of their own repetition distances (a loosely repeating activity is "
                "not held to the take's tightest); 0 = one cut for the take"});
    held_fixed({"behaviour_refine_s", b.refine_frames / 30.0, 0.0, 4.0, 1.0, "s",
                "the behaviours lma keeps whole: how far a boundary may move from its novelty peak to where "
                "the two activities split the frames best; 0 = at the peak"});
    return specs;
  }

  std::vector<Segment> segment(const SegmentationInput& input, const MethodParams& params) const override {
    const std::vector<LimbScore> limbs = score_limbs(input, params);
    std::vector<Segment> out = decode(input, limbs, behaviour_candidates(input, params, limbs), params, nullptr);
    keep_behaviours_whole(input, params, limbs, out, nullptr);
    return out;
  }

  std::vector<ScoredPair> candidate_pairs(const SegmentationInput& input,
                                          const MethodParams& params) const override {
    std::vector<ScoredPair> pairs;
    for (const LimbScore& l : score_limbs(input, params)) {
      for (std::size_t c = 0; c < l.analysis.candidates.size(); ++c) {
        pairs.push_back(ScoredPair{l.analysis.candidates[c].first, l.analysis.candidates[c].last, l.score[c]});
      }
    }
    return pairs;
  }

  std::vector<LmaLimbAnalysis> picture(const SegmentationInput& input, const MethodParams& params,
                                       std::vector<Segment>* segments) const {
    std::vector<LimbScore> limbs = score_limbs(input, params);
    std::vector<std::vector<Segment>> per_limb;
    std::vector<Segment> merged = decode(input, limbs, behaviour_candidates(input, params, limbs), params, &per_limb);
    keep_behaviours_whole(input, params, limbs, merged, &per_limb);
    if (segments != nullptr) *segments = merged;
    std::vector<LmaLimbAnalysis> out;
    for (std::size_t k = 0; k < limbs.size(); ++k) {
      LmaLimbAnalysis a = std::move(limbs[k].analysis);
      const int n = a.band.frames();
      // Dark = likely: the band holds -score, rescaled to [0, 1] over the candidates.
      double lo = 0.0, hi = 1.0;
      if (!limbs[k].score.empty()) {
        lo = *std::min_element(limbs[k].score.begin(), limbs[k].score.end());
        hi = *std::max_element(limbs[k].score.begin(), limbs[k].score.end());
      }
      const double span = hi > lo ? hi - lo : 1.0;
      for (std::size_t c = 0; c < a.candidates.size(); ++c) {
        a.band.set(a.candidates[c].first, a.candidates[c].last, static_cast<float>((hi - limbs[k].score[c]) / span));
      }
      const std::size_t frames_n = static_cast<std::size_t>(n);
      a.start_score.assign(frames_n, 0.f);
      a.end_score.assign(frames_n, 0.f);
      a.start_smooth.assign(frames_n, 0.f);
      a.end_smooth.assign(frames_n, 0.f);
      start_end_scores(a.band, Span<float>(a.start_score), Span<float>(a.end_score));
      const float sigma = static_cast<float>(param(params, "sigma_frames"));
      gaussian_smooth(Span<const float>(a.start_score), sigma, Span<float>(a.start_smooth));
      gaussian_smooth(Span<const float>(a.end_score), sigma, Span<float>(a.end_smooth));
      a.segments = per_limb[k];
      a.start_minima.clear();
      a.end_minima.clear();
      for (const Segment& s : a.segments) {
        a.start_minima.push_back(s.start_frame30);
        a.end_minima.push_back(s.end_frame30);
      }
      out.push_back(std::move(a));
    }
    return out;
  }

  std::size_t warm(const SegmentationInput& input, const MethodParams& params, const std::atomic<bool>* cancel) const {
    if (input.effort_model == nullptr || !input.repeated) return 0;
    const BodyTracks& tracks = require_tracks(input, name());
    LmaOptions options = limb_analysis_options(input, params, tracks);
    std::size_t computed = 0;
    for (Limb limb : selected_limbs(tracks, param(params, "limbs"), param(params, "arm"))) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) break;
      const std::vector<LimbFrame> frames = limb_frames(tracks, limb);
      const std::shared_ptr<FeatureCacheSlot> slot = feature_cache_for(track_key(input, frames, limb));
      std::unique_lock<std::mutex> hold(slot->mutex, std::try_to_lock);
      if (!hold.owns_lock()) continue;  // an analysis of the track runs now
      computed += warm_limb_lma(*input.effort_model, frames, slot->bind(options, frames, *input.effort_model), cancel);
    }
    return computed;
  }

  // lma_pair_samples() (lma_segmenter.h): every term computed (weight 1 where `params` has 0,
  // which changes no candidate), then standardised over all limbs' candidates.
  std::vector<PairSample> samples(const SegmentationInput& input, const MethodParams& params) const {
    MethodParams all = params;
    for (int t = 0; t < kPairTermCount; ++t) {
      double& w = all[std::string("w_") + pair_term_name(static_cast<PairTerm>(t))];
      if (w == 0.0) w = 1.0;
    }
    PairTerms terms;
    const std::vector<LimbScore> limbs = score_limbs(input, all, &terms);
    std::array<std::vector<double>, kPairTermCount> z;
    for (std::size_t t = 0; t < z.size(); ++t) z[t] = standardized_term(terms[t]);
    const double gate = activity_gate(limbs, params);
    std::vector<PairSample> out;
    for (const LimbScore& l : limbs) {
      for (std::size_t c = 0; c < l.analysis.candidates.size(); ++c) {
        PairSample s;
        s.start_frame30 = l.analysis.candidates[c].first;
        s.end_frame30 = l.analysis.candidates[c].last;
        s.eligible = l.peak_speed[c] >= gate;
        for (std::size_t t = 0; t < z.size(); ++t) s.z[t] = z[t][out.size()];
        out.push_back(s);
      }
    }
    return out;
  }

  // lma_term_moments() (lma_segmenter.h): the raw terms of every limb's candidates.
  PairTermMoments term_moments(const SegmentationInput& input, const MethodParams& params) const {
    PairTerms terms;
    (void)score_limbs(input, params, &terms);
    PairTermMoments moments;
    double row[kPairTermCount] = {};
    for (std::size_t c = 0; c < terms[0].size(); ++c) {
      for (int t = 0; t < kPairTermCount; ++t) {
        const std::vector<double>& term = terms[static_cast<std::size_t>(t)];
        row[t] = c < term.size() ? term[c] : 0.0;
      }
      moments.add(row);
    }
    return moments;
  }

  // speculate_lma_analyses() (lma_segmenter.h).
  std::size_t speculate(const SegmentationInput& input, const MethodParams& params, double reach,
                        const std::atomic<bool>* cancel) const {
    if (input.effort_model == nullptr || !input.repeated || param(params, "dense") >= 0.5) return 0;
    // The editor's slider moves the absolute threshold; a calibrated one has no slider yet.
    if (param(params, "pruned_speed_fraction") > 0.0) return 0;
    const BodyTracks& tracks = require_tracks(input, name());
    const LmaOptions options = limb_analysis_options(input, params, tracks);
    const double at = options.pruned_speed_threshold;
    // A limb's boundaries are its speed minima below the threshold (pruned_boundaries), so
    // they change only where the threshold passes a minimum's speed v: going up, at any
    // threshold just above v (v joins); going down, at v itself (v and those above it leave).
    // The slider may go either way: the nearest changes up and down of every limb come first
    // (a limb's minima are often denser on one side), kSpeculatedPerLimb / 2 each way.
    struct Guess {
      std::size_t rank;  // 0 = the limb's nearest change in its direction
      std::size_t limb;
      double threshold;
    };
    std::vector<Guess> guesses;
    const std::vector<Limb> limbs = selected_limbs(tracks, param(params, "limbs"), param(params, "arm"));
    std::vector<std::vector<LimbFrame>> frames;
    for (std::size_t i = 0; i < limbs.size(); ++i) {
      frames.push_back(limb_frames(tracks, limbs[i]));
      const std::vector<double> speed = distal_speed(frames.back(), 30.0, options.speed_sigma_s);
      std::vector<double> up, down;
      for (int m : local_minima(speed)) {
        const double v = speed[static_cast<std::size_t>(m)];
        if (v >= at && v <= at + reach) up.push_back(std::nextafter(v, 1e300));
        if (v < at && v >= at - reach) down.push_back(v);
      }
      std::sort(up.begin(), up.end());
      std::sort(down.begin(), down.end(), std::greater<double>());
      for (std::size_t r = 0; r < kSpeculatedPerLimb / 2; ++r) {
        if (r < up.size()) guesses.push_back({r, i, up[r]});
        if (r < down.size()) guesses.push_back({r, i, down[r]});
      }
    }
    std::stable_sort(guesses.begin(), guesses.end(), [](const Guess& a, const Guess& b) { return a.rank < b.rank; });
    std::size_t computed = 0;
    for (const Guess& g : guesses) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) break;
      LmaOptions o = options;
      o.pruned_speed_threshold = g.threshold;
      o.cancel = cancel;
      bool fresh = false;
      try {
        limb_entry(input, params, o, frames[g.limb], limbs[g.limb], &fresh);
      } catch (const LmaCancelled&) {
        break;
      }
      computed += fresh ? 1 : 0;
    }
    return computed;
  }

 private:
  struct LimbScore {
    Limb limb = Limb::kRightArm;
    LmaLimbAnalysis analysis;
    std::vector<double> score;  // one per analysis.candidates
    std::vector<float> sorted_score;
    std::vector<double> peak_speed;  // per candidate: the end effector's top speed inside, body units/s
    double speed_scale = 0.0;        // the limb's 95th-percentile speed over the take (limb_speed_scale)
  };

  // The shipped weights are the runtime's (pair_terms.h: learned from truth, docs/benchmark.md),
  // so that the stream scores as `labanseg segment` does.
  static double default_weight(PairTerm term) { return default_pair_weights()[static_cast<std::size_t>(term)]; }

  // What a limb's score depends on besides the weights; the ensemble run behind it is the
  // cost, so it is kept for the last few limbs seen (the tuner re-segments the same takes with
  // other decoder parameters many times).
  struct CacheKey {
    const BodyTracks* tracks = nullptr;
    const EffortModel* model = nullptr;
    std::size_t frames = 0;
    double fingerprint = 0.0;  // guards against a new take at a reused address
    Limb limb = Limb::kRightArm;
    // Pruned search: the boundaries the speed threshold gives (a threshold that moves none of a
    // limb's reuses its analysis); empty in the dense search.
    std::vector<int> boundaries;
    double dense = 0.0;
    int window = 0, max_frames = 0;
    bool sees_after_end = true;  // effort_after_end (the pair terms' view past a candidate's end)
    bool operator==(const CacheKey& o) const {
      return tracks == o.tracks && model == o.model && frames == o.frames && fingerprint == o.fingerprint &&
             limb == o.limb && boundaries == o.boundaries && dense == o.dense && window == o.window &&
             max_frames == o.max_frames && sees_after_end == o.sees_after_end;
    }
  };
  struct CacheEntry {
    CacheKey key;
    std::shared_ptr<const LmaLimbAnalysis> analysis;
    std::shared_ptr<const PairTerms> terms;
    std::shared_ptr<const std::vector<double>> peak_speed;
    double speed_scale = 0.0;  // limb_speed_scale() of the limb's speed
  };
  // Enough for one take's limbs and the idle-time analyses around the threshold on show
  // (speculate(): kSpeculatedPerLimb a limb), and for the tuner's benchmark suite (28 takes x 4
  // limbs at two thresholds: docs/benchmark.md; 80 made every evaluation recompute every limb);
  // ~1 MB each on a 38 s take (the band).
  static constexpr std::size_t kCacheEntries = 256;

  // Raw range features of the last few limb tracks (RangeFeatureCache), when the input says
  // the take is segmented repeatedly (the editor): a new pruned speed threshold or Effort
  // window moves a few candidate boundaries, and only the frame ranges no earlier analysis of
  // the track read are computed. The first analysis (opening a take) fills it, which costs
  // the memory's first touch (measured on CMU 86_01 here: 0.3 -> 1.1 s for the four limbs;
  // changes after it 0.3 -> ~0.1 s without the editor drawing). 4 tracks (one take's limbs) of
  // at most 256 MB each (~90,000 ranges; 86_01's limbs read 14,000-31,000 at the default
  // threshold, and the editor's idle-time warm-up (warm()) adds those one slider step up: at
  // 128 MB it had no room, and the current candidates' rows were the oldest to go).
  struct FeatureCacheSlot {
    CacheKey track;  // the track fields only (tracks, model, frames, fingerprint, limb)
    std::mutex mutex;  // held while an analysis reads or fills the cache (and the bank)
    RangeFeatureCache cache{std::size_t{256} << 20};
    FeatureBank bank;  // the track's, prepared by the first analysis (1.8-5 ms a limb on 86_01)
    bool bank_ready = false;

    // Options for an analysis of `frames` through this slot (the caller holds `mutex`).
    LmaOptions bind(LmaOptions options, const std::vector<LimbFrame>& frames, const EffortModel& model) {
      if (!bank_ready) {
        prepare_limb_bank(model, frames, bank);
        bank_ready = true;
      }
      options.feature_cache = &cache;
      options.feature_bank = &bank;
      return options;
    }
  };
  static constexpr std::size_t kFeatureCaches = 4;

  // `track`: track_key()'s fields only.
  std::shared_ptr<FeatureCacheSlot> feature_cache_for(const CacheKey& track) const {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    for (const std::shared_ptr<FeatureCacheSlot>& slot : feature_caches_) {
      if (slot->track == track) return slot;
    }
    auto slot = std::make_shared<FeatureCacheSlot>();
    slot->track = track;
    feature_caches_.push_back(slot);
    if (feature_caches_.size() > kFeatureCaches) feature_caches_.erase(feature_caches_.begin());
    return slot;
  }

  static double fingerprint(const std::vector<LimbFrame>& frames) {
    double f = 0.0;
    for (std::size_t i = 0; i < frames.size(); i += 97) {
      f += double(frames[i].distal.x) * 1.3 + double(frames[i].distal.y) * 0.7 + double(frames[i].middle.z);
    }
    return f;
  }

  // The analysis options of every limb for `params` (the Effort windows only when a pair term reads them).
  static LmaOptions limb_analysis_options(const SegmentationInput& input, const MethodParams& params,
                                          const BodyTracks& tracks) {
    const bool effort_windows = param(params, std::string("w_") + pair_term_name(PairTerm::kEffortChange)) != 0.0 ||
                                param(params, std::string("w_") + pair_term_name(PairTerm::kEffortContrast)) != 0.0;
    LmaOptions options = lma_options(params, input.threads);
    options.effort_window_frames = effort_windows ? static_cast<int>(param(params, "effort_window_frames")) : 0;
    options.max_segment_frames = static_cast<int>(std::lround(param(params, "max_length_s") * 30.0));
    options.pruned_speed_fraction = param(params, "pruned_speed_fraction");
    options.gaps = gap_spans(long_gaps(tracks));  // no candidate across a long gap (track_gaps.h)
    return options;
  }

  // The track fields of a key (what a FeatureCacheSlot is for).
  static CacheKey track_key(const SegmentationInput& input, const std::vector<LimbFrame>& frames, Limb limb) {
    CacheKey key;
    key.tracks = input.tracks;
    key.model = input.effort_model;
    key.frames = frames.size();
    key.fingerprint = fingerprint(frames);
    key.limb = limb;
    return key;
  }

  static CacheKey limb_key(const SegmentationInput& input, const MethodParams& params, const LmaOptions& options,
                           const std::vector<LimbFrame>& frames, Limb limb) {
    CacheKey key = track_key(input, frames, limb);
    if (options.search == SearchMode::kPruned) key.boundaries = pruned_boundaries(frames, options);
    key.dense = param(params, "dense");
    key.window = options.effort_window_frames;
    key.max_frames = options.max_segment_frames;
    key.sees_after_end = param(params, "effort_after_end") >= 0.5;
    return key;
  }

  // The limb's analysis for `options` with its pair terms and peak speeds: the cached one when
  // an earlier call made it (it becomes the most recently used), else computed (through the
  // track's feature cache when the take is segmented repeatedly) and kept. `computed` (optional)
  // says which. Throws what analyse_limb_lma() throws; a cancelled analysis is not kept.
  CacheEntry limb_entry(const SegmentationInput& input, const MethodParams& params, const LmaOptions& options,
                        const std::vector<LimbFrame>& frames, Limb limb, bool* computed = nullptr) const {
    const CacheKey key = limb_key(input, params, options, frames, limb);
    if (computed != nullptr) *computed = false;
    {
      std::lock_guard<std::mutex> lock(cache_mutex_);
      const auto it = std::find_if(cache_.begin(), cache_.end(), [&](const CacheEntry& e) { return e.key == key; });
      if (it != cache_.end()) {
        std::rotate(it, it + 1, cache_.end());
        return cache_.back();
      }
    }
    // When the take is segmented repeatedly: the track's feature cache, unless another
    // analysis of the same track holds it now.
    const std::shared_ptr<FeatureCacheSlot> slot =
        input.repeated ? feature_cache_for(track_key(input, frames, limb)) : nullptr;
    std::unique_lock<std::mutex> hold;
    if (slot) hold = std::unique_lock<std::mutex>(slot->mutex, std::try_to_lock);
    const LmaOptions limb_options = hold.owns_lock() ? slot->bind(options, frames, *input.effort_model) : options;
    auto analysis = std::make_shared<LmaLimbAnalysis>(analyse_limb_lma(*input.effort_model, frames, limb, limb_options));
    if (hold.owns_lock()) hold.unlock();
    const std::vector<double> speed = distal_speed(frames, 30.0, options.speed_sigma_s);
    PairTermInput in;
    in.speed = &speed;
    in.frames = &frames;
    in.candidates = &analysis->candidates;
    in.ensemble = &analysis->ensemble;
    if (!analysis->boundary_before.empty()) {
      in.boundary_effort =
          BoundaryEffort{&analysis->candidate_frames, &analysis->boundary_before, &analysis->boundary_after,
                         key.sees_after_end, options.effort_window_frames, static_cast<int>(frames.size()) - 1};
    }
    CacheEntry entry;
    entry.key = key;
    entry.terms = std::make_shared<const PairTerms>(compute_pair_terms(in));
    entry.peak_speed = std::make_shared<const std::vector<double>>(peak_speeds(speed, analysis->candidates));
    entry.speed_scale = limb_speed_scale(speed);
    entry.analysis = std::move(analysis);
    if (computed != nullptr) *computed = true;
    std::lock_guard<std::mutex> lock(cache_mutex_);
    cache_.push_back(entry);
    if (cache_.size() > kCacheEntries) cache_.erase(cache_.begin());  // the least recently used
    return entry;
  }

  // `terms_out` (optional) receives every limb's terms, limb after limb as the scores are.
  std::vector<LimbScore> score_limbs(const SegmentationInput& input, const MethodParams& params,
                                     PairTerms* terms_out = nullptr) const {
    if (input.effort_model == nullptr) throw InputError("method lma needs an Effort model (--model FILE)");
    const BodyTracks& tracks = require_tracks(input, name());
    PairWeights weights{};
    for (int t = 0; t < kPairTermCount; ++t) {
      weights[static_cast<std::size_t>(t)] =
          param(params, std::string("w_") + pair_term_name(static_cast<PairTerm>(t)));
    }
    const LmaOptions options = limb_analysis_options(input, params, tracks);
    const std::vector<Limb> limbs = selected_limbs(tracks, param(params, "limbs"), param(params, "arm"));
    const std::vector<double> body_speed = weights[static_cast<std::size_t>(PairTerm::kBodyDepth)] != 0.0
                                               ? whole_body_speed(tracks, limbs, options.speed_sigma_s)
                                               : std::vector<double>();
    std::vector<LimbScore> out;
    PairTerms all_terms;
    for (Limb limb : limbs) {
      const std::vector<LimbFrame> frames = limb_frames(tracks, limb);
      const CacheEntry entry = limb_entry(input, params, options, frames, limb);
      LimbScore l;
      l.limb = limb;
      l.analysis = *entry.analysis;
      l.peak_speed = *entry.peak_speed;
      for (std::size_t t = 0; t < all_terms.size(); ++t) {
        all_terms[t].insert(all_terms[t].end(), (*entry.terms)[t].begin(), (*entry.terms)[t].end());
      }
      l.speed_scale = entry.speed_scale;
      if (weights[static_cast<std::size_t>(PairTerm::kLength)] != 0.0) {  // depends on a parameter: not cached
        std::vector<double>& length = all_terms[static_cast<std::size_t>(PairTerm::kLength)];
        length.resize(length.size() - l.analysis.candidates.size());
        const double typical_s = param(params, "length_prior_s");
        for (const CandidateSpan& c : l.analysis.candidates) length.push_back(length_term(c.first, c.last, typical_s));
      }
      if (!body_speed.empty()) {  // depends on every limb, so it is not cached with the limb's terms
        std::vector<double>& body = all_terms[static_cast<std::size_t>(PairTerm::kBodyDepth)];
        body.resize(body.size() - l.analysis.candidates.size());
        for (const CandidateSpan& c : l.analysis.candidates) body.push_back(depth_term(body_speed, c.first, c.last));
      }
      out.push_back(std::move(l));
    }
    // z-scores over every limb's candidates together, so that a limb that hardly moves (a leg
    // during arm gestures) does not get its own best candidates inflated to the arms' level.
    const std::vector<double> score = combine_pair_terms(all_terms, weights);
    if (terms_out != nullptr) *terms_out = all_terms;
    std::size_t offset = 0;
    for (LimbScore& l : out) {
      const std::size_t n = l.analysis.candidates.size();
      l.score.assign(score.begin() + static_cast<std::ptrdiff_t>(offset),
                     score.begin() + static_cast<std::ptrdiff_t>(offset + n));
      offset += n;
      l.sorted_score.assign(l.score.begin(), l.score.end());
      std::sort(l.sorted_score.begin(), l.sorted_score.end());
    }
    return out;
  }

  // Per 30 Hz frame the fastest of the selected limbs' end effectors (body frame) and of the
  // pelvis in the world (its travel: walking, turning on the spot shows in the legs), body units/s.
  static std::vector<double> whole_body_speed(const BodyTracks& tracks, const std::vector<Limb>& limbs, double sigma_s) {
    std::vector<double> body(static_cast<std::size_t>(tracks.frame_count()), 0.0);
    for (Limb limb : limbs) {
      const std::vector<double> s = distal_speed(limb_frames(tracks, limb), tracks.fps, sigma_s);
      for (std::size_t f = 0; f < body.size() && f < s.size(); ++f) body[f] = std::max(body[f], s[f]);
    }
    std::vector<LimbFrame> pelvis(body.size());
    const float scale = tracks.body_scale_m > 0.f ? tracks.body_scale_m : 1.f;
    for (std::size_t f = 0; f < body.size(); ++f) pelvis[f].distal = tracks.world[f][JointRole::kPelvis] * (1.f / scale);
    const std::vector<double> travel = distal_speed(pelvis, tracks.fps, sigma_s);
    for (std::size_t f = 0; f < body.size(); ++f) body[f] = std::max(body[f], travel[f]);
    return body;
  }

  // The end effector's top speed over each candidate (body units/s).
  static std::vector<double> peak_speeds(const std::vector<double>& speed, const std::vector<CandidateSpan>& candidates) {
    std::vector<double> peaks;
    peaks.reserve(candidates.size());
    for (const CandidateSpan& c : candidates) {
      double peak = 0.0;
      for (int f = std::max(0, c.first); f <= c.last && f < static_cast<int>(speed.size()); ++f) {
        peak = std::max(peak, speed[static_cast<std::size_t>(f)]);
      }
      peaks.push_back(peak);
    }
    return peaks;
  }

  // The decoder's activity gate, body units/s: min_peak_speed, or when min_peak_fraction > 0
  // that share of the fastest limb's speed scale (calibrated on the take).
  static double activity_gate(const std::vector<LimbScore>& limbs, const MethodParams& params) {
    if (param(params, "min_peak_fraction") <= 0.0) return param(params, "min_peak_speed");
    double scale = 0.0;
    for (const LimbScore& l : limbs) scale = std::max(scale, l.speed_scale);
    return param(params, "min_peak_fraction") * scale;
  }

  // A stretch between two activity changes (activity_change.h) as one candidate motion of the
  // limb that moves most in it, with the Effort of that limb over the stretch.
  struct BehaviourCandidate {
    Segment segment;
    double score = 0.0;  // as the pair score: compared with select_threshold by the decoder
  };
  // Behaviour candidates join a boundary to the next ones up to this many boundaries on (a weak
  // change inside a motion costs the candidate that skips it its inner peak's strength).
  static constexpr int kBehaviourReach = 3;
  static constexpr int kBehaviourHalfWidthFrames = 30;  // 1 s at 30 Hz: the novelty kernel's half-width
  static constexpr int kBehaviourMinGapFrames = 60;     // 2 s: the closest two activity changes
  static constexpr int kBehaviourMaxFrames = 600;       // 20 s: the longest behaviour candidate

  // A value computed from a take's frames and up to three settings (cached_for_take).
  using SettingsKey = std::array<double, 3>;
  template <typename T>
  struct TakeEntry {
    const BodyTracks* tracks = nullptr;
    std::size_t frames = 0;
    double fingerprint = 0.0;
    SettingsKey settings{};
    std::shared_ptr<const T> value;
  };

  // The take's novelty curve (cached per track: it depends on the frames only).
  std::shared_ptr<const std::vector<double>> novelty_for(const BodyTracks& tracks) const {
    return cached_for_take(tracks, {}, novelty_cache_, [&tracks] {
      return activity_novelty(pose_descriptors(tracks), kBehaviourHalfWidthFrames);
    });
  }

  // The take's behaviours at lma's behaviour settings (cached per track and settings).
  std::shared_ptr<const BehaviourSegmentation> behaviours_for(const BodyTracks& tracks, const MethodParams& params) const {
    const BehaviourOptions options = lma_behaviour_options(params);
    const SettingsKey settings = {double(options.activity_window_frames), options.type_scale, double(options.refine_frames)};
    return cached_for_take(tracks, settings, behaviour_cache_, [&] { return find_behaviours(tracks, options); });
  }

  // What `compute` makes of `tracks` at `settings`, kept in `cache` for the last kTakeEntries
  // takes and settings (the tuner segments the same takes many times); a take is known by its
  // address, length and a fingerprint of its frames (a new take at a reused address differs in it).
  template <typename T, typename Compute>
  std::shared_ptr<const T> cached_for_take(const BodyTracks& tracks, const SettingsKey& settings,
                                           std::vector<TakeEntry<T>>& cache, Compute compute) const {
    double print = 0.0;
    for (std::size_t f = 0; f < tracks.body.size(); f += 97) {
      print += double(tracks.body[f][JointRole::kRightWrist].x) * 1.3 + double(tracks.body[f][JointRole::kHead].y);
    }
    std::lock_guard<std::mutex> lock(cache_mutex_);
    for (const TakeEntry<T>& e : cache) {
      if (e.tracks == &tracks && e.frames == tracks.body.size() && e.fingerprint == print && e.settings == settings) {
        return e.value;
      }
    }
    auto value = std::make_shared<const T>(compute());
    cache.push_back({&tracks, tracks.body.size(), print, settings, value});
    if (cache.size() > kTakeEntries) cache.erase(cache.begin());
    return value;
  }

  // behaviour_fraction > 0 and decoder 1: every stretch from a boundary (the take's ends and its
  // novelty peaks) to one of the next kBehaviourReach, 1-20 s long, across no long gap, in which
  // some limb passes the activity gate. Its score is behaviour_score times the weaker end's peak
  // (relative to the largest; the take's ends count 1) less the strongest peak inside.
  std::vector<BehaviourCandidate> behaviour_candidates(const SegmentationInput& input, const MethodParams& params,
                                                       const std::vector<LimbScore>& limbs) const {
    const double fraction = param(params, "behaviour_fraction");
    if (fraction <= 0.0 || param(params, "decoder") < 0.5 || limbs.empty()) return {};
    const BodyTracks& tracks = require_tracks(input, name());
    const int n = tracks.frame_count();
    const std::shared_ptr<const std::vector<double>> novelty = novelty_for(tracks);
    const double top = *std::max_element(novelty->begin(), novelty->end());
    if (top <= 0.0) return {};
    std::vector<int> bounds = {0};
    for (int p : novelty_peaks(*novelty, fraction, kBehaviourMinGapFrames)) bounds.push_back(p);
    bounds.push_back(n - 1);
    auto strength = [&](std::size_t b) {
      return b == 0 || b + 1 == bounds.size() ? 1.0 : (*novelty)[static_cast<std::size_t>(bounds[b])] / top;
    };
    const LmaOptions options = limb_analysis_options(input, params, tracks);
    const std::vector<std::vector<double>> speeds = limb_speeds(tracks, limbs, options);
    const double gate = activity_gate(limbs, params);
    std::vector<BehaviourCandidate> out;
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      double inner = 0.0;
      for (std::size_t j = i + 1; j < bounds.size() && j <= i + kBehaviourReach; ++j) {
        if (j > i + 1) inner = std::max(inner, strength(j - 1));
        const int first = bounds[i], last = bounds[j];
        if (last - first + 1 > kBehaviourMaxFrames) break;
        if (last - first + 1 < kMinSegmentFrames || overlaps_gap(first, last, options.gaps)) continue;
        double carrier_peak = 0.0;
        const std::size_t carrier = fastest_limb(speeds, first, last, carrier_peak);
        if (carrier_peak < gate) continue;
        BehaviourCandidate b;
        b.segment.start_frame30 = first;
        b.segment.end_frame30 = last;
        b.segment.limb = limb_name(limbs[carrier].limb);
        const double stands_out = std::min(strength(i), strength(j)) - inner;
        b.segment.confidence = std::clamp(stands_out, 0.0, 1.0);
        b.score = param(params, "behaviour_score") * stands_out;
        out.push_back(b);
      }
    }
    return out;
  }

  // Each limb's end-effector speed per 30 Hz frame (body units/s), as the limb analysis smooths it.
  static std::vector<std::vector<double>> limb_speeds(const BodyTracks& tracks, const std::vector<LimbScore>& limbs,
                                                      const LmaOptions& options) {
    std::vector<std::vector<double>> speeds;
    for (const LimbScore& l : limbs) speeds.push_back(distal_speed(limb_frames(tracks, l.limb), 30.0, options.speed_sigma_s));
    return speeds;
  }

  // The limb (index into `speeds`) whose end effector is fastest in frames [first, last], and
  // that top speed.
  static std::size_t fastest_limb(const std::vector<std::vector<double>>& speeds, int first, int last, double& top) {
    std::size_t carrier = 0;
    top = -1.0;
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      const double peak = *std::max_element(speeds[k].begin() + first, speeds[k].begin() + last + 1);
      if (peak > top) carrier = k, top = peak;
    }
    return carrier;
  }

  // Share of the active frames of [first, last] (some limb faster than `rest_speed`) outside
  // the segments `touching` (indices into `out`); 0 when no frame is active.
  static double unexplained_share(const std::vector<std::vector<double>>& speeds, int first, int last,
                                  double rest_speed, const std::vector<Segment>& out,
                                  const std::vector<std::size_t>& touching) {
    int active = 0, outside = 0;
    for (int f = first; f <= last; ++f) {
      bool moving = false;
      for (const std::vector<double>& speed : speeds) moving = moving || speed[static_cast<std::size_t>(f)] > rest_speed;
      if (!moving) continue;
      ++active;
      const bool explained = std::any_of(touching.begin(), touching.end(), [&](std::size_t i) {
        return out[i].start_frame30 <= f && f <= out[i].end_frame30;
      });
      if (!explained) ++outside;
    }
    return active == 0 ? 0.0 : static_cast<double>(outside) / active;
  }

  // Each behaviour of the take (behaviours.h, its shipped options) that the decoder's motions
  // touch at most behaviour_motions times (when >= 0), or whose active frames they leave
  // unexplained for at least the share behaviour_unexplained (when > 0), becomes one motion of
  // the limb moving most in it, replacing those motions, when that limb passes the activity
  // gate (behaviour_min_peak_speed, or the decoder's) and the behaviour crosses no long gap; its
  // span is the behaviour's less behaviour_trim_s where it meets a neighbour. An activity the
  // pair candidates cannot hold whole (a bow longer than max_length_s, a wave of many strokes,
  // or one the decoder chose nothing in) is then one motion; a behaviour of separate motions
  // with rests between keeps them. The motion's confidence is how much its weaker end stands
  // out on the novelty curve (the take's ends: 1).
  void keep_behaviours_whole(const SegmentationInput& input, const MethodParams& params,
                             const std::vector<LimbScore>& limbs, std::vector<Segment>& out,
                             std::vector<std::vector<Segment>>* per_limb) const {
    const double most = param(params, "behaviour_motions");
    const double unexplained = param(params, "behaviour_unexplained");
    if ((most < 0.0 && unexplained <= 0.0) || limbs.empty()) return;
    const BodyTracks& tracks = require_tracks(input, name());
    const std::shared_ptr<const BehaviourSegmentation> found = behaviours_for(tracks, params);
    if (found->behaviours.empty()) return;
    const LmaOptions options = limb_analysis_options(input, params, tracks);
    const std::vector<std::vector<double>> speeds = limb_speeds(tracks, limbs, options);
    const double own_gate = param(params, "behaviour_min_peak_speed");
    const double gate = own_gate >= 0.0 ? own_gate : activity_gate(limbs, params);
    const int last_frame = tracks.frame_count() - 1;
    const int trim = static_cast<int>(std::lround(param(params, "behaviour_trim_s") * 30.0));  // 30 Hz frames
    const double top = found->novelty.empty() ? 0.0 : *std::max_element(found->novelty.begin(), found->novelty.end());
    auto stands_out = [&](int frame) {
      if (frame <= 0 || frame >= last_frame || top <= 0.0) return 1.0;
      return std::clamp(found->novelty[static_cast<std::size_t>(frame)] / top, 0.0, 1.0);
    };
    std::vector<bool> replaced(out.size(), false);
    std::vector<Segment> whole;
    for (const Behaviour& b : found->behaviours) {
      const int first = b.start_frame30, last = std::min(b.end_frame30, last_frame);
      if (last - first + 1 < kMinSegmentFrames || overlaps_gap(first, last, options.gaps)) continue;
      std::vector<std::size_t> touching;
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (out[i].start_frame30 <= last && out[i].end_frame30 >= first) touching.push_back(i);
      }
      const bool few_motions = most >= 0.0 && static_cast<double>(touching.size()) <= most;
      if (!few_motions && (unexplained <= 0.0 || unexplained_share(speeds, first, last, options.pruned_speed_threshold,
                                                                   out, touching) < unexplained)) {
        continue;
      }
      double carrier_peak = 0.0;
      const std::size_t carrier = fastest_limb(speeds, first, last, carrier_peak);
      if (carrier_peak < gate) continue;  // nothing moves in it: a hold, not a motion
      // Less the transitions to the neighbouring behaviours (none at the take's ends).
      const int motion_first = first > 0 ? first + trim : first;
      const int motion_last = last < last_frame ? last - trim : last;
      if (motion_last - motion_first + 1 < kMinSegmentFrames) continue;
      Segment motion;
      motion.start_frame30 = motion_first;
      motion.end_frame30 = motion_last;
      motion.limb = limb_name(limbs[carrier].limb);
      motion.confidence = std::min(stands_out(first), stands_out(last + 1));
      behaviour_effort(input, motion);
      for (std::size_t i : touching) replaced[i] = true;
      whole.push_back(motion);
    }
    if (whole.empty()) return;
    // The per-limb row (aligned with `limbs`) a segment of `limb` is in; none for merged ones.
    auto row_of = [&](const std::string& limb) -> std::vector<Segment>* {
      for (std::size_t k = 0; per_limb != nullptr && k < limbs.size() && k < per_limb->size(); ++k) {
        if (limb_name(limbs[k].limb) == limb) return &(*per_limb)[k];
      }
      return nullptr;
    };
    std::vector<Segment> kept;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!replaced[i]) {
        kept.push_back(std::move(out[i]));
      } else if (std::vector<Segment>* row = row_of(out[i].limb)) {
        row->erase(std::remove_if(row->begin(), row->end(), [&](const Segment& s) {
          return s.start_frame30 == out[i].start_frame30 && s.end_frame30 == out[i].end_frame30;
        }), row->end());
      }
    }
    for (const Segment& motion : whole) {
      kept.push_back(motion);
      if (std::vector<Segment>* row = row_of(motion.limb)) row->push_back(motion);
    }
    sort_by_span(kept);
    if (per_limb != nullptr) {
      for (std::vector<Segment>& row : *per_limb) sort_by_span(row);
    }
    out = std::move(kept);
  }

  static void sort_by_span(std::vector<Segment>& segments) {
    std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
      return a.start_frame30 != b.start_frame30 ? a.start_frame30 < b.start_frame30 : a.end_frame30 < b.end_frame30;
    });
  }

  // The Effort of stretches of a take, by model, limb and span: a behaviour's span and limb are
  // the same whatever the decoder's parameters, and the editor re-segments on every slider move.
  struct StretchEfforts {
    using Key = std::tuple<const EffortModel*, std::string, int, int>;  // model, limb, first, last
    mutable std::mutex mutex;
    mutable std::map<Key, std::optional<std::array<float, kEffortOutputCount>>> by_span;  // nullopt: too short
    StretchEfforts() = default;
    StretchEfforts(StretchEfforts&& fresh) noexcept : by_span(std::move(fresh.by_span)) {}  // for cached_for_take
  };

  // The Effort of a behaviour segment: the shift ensemble of its limb over the whole stretch
  // (kept per take: stretch_efforts_).
  void behaviour_effort(const SegmentationInput& input, Segment& segment) const {
    const BodyTracks& tracks = *input.tracks;
    const std::shared_ptr<const StretchEfforts> known =
        cached_for_take(tracks, {}, stretch_efforts_, [] { return StretchEfforts{}; });
    const StretchEfforts::Key key{input.effort_model, segment.limb, segment.start_frame30, segment.end_frame30};
    std::lock_guard<std::mutex> lock(known->mutex);
    auto it = known->by_span.find(key);
    if (it == known->by_span.end()) it = known->by_span.emplace(key, stretch_effort(input, segment)).first;
    if (!it->second) return;  // too short for the ensemble's shifts: the segment keeps no Effort
    segment.has_effort = true;
    segment.effort = *it->second;
  }

  static std::optional<std::array<float, kEffortOutputCount>> stretch_effort(const SegmentationInput& input,
                                                                             const Segment& segment) {
    for (int l = 0; l < kLimbCount; ++l) {
      const Limb limb = static_cast<Limb>(l);
      if (limb_name(limb) != segment.limb) continue;
      const std::vector<LimbFrame> frames = limb_frames(*input.tracks, limb);
      FeatureBank bank;
      prepare_limb_bank(*input.effort_model, frames, bank);
      const CandidateSpan span{segment.start_frame30, segment.end_frame30};
      EnsembleOptions eo;
      EnsembleResult r;
      if (evaluate_shift_ensemble(*input.effort_model, bank, Span<const CandidateSpan>(&span, 1), eo, r) != Status::kOk) {
        return std::nullopt;
      }
      std::array<float, kEffortOutputCount> effort{};
      std::copy(r.mean_outputs.begin(), r.mean_outputs.begin() + kEffortOutputCount, effort.begin());
      return effort;
    }
    return std::nullopt;
  }

  static constexpr std::size_t kTakeEntries = 64;  // the tuner's suite: 28 takes
  mutable std::vector<TakeEntry<std::vector<double>>> novelty_cache_;
  mutable std::vector<TakeEntry<BehaviourSegmentation>> behaviour_cache_;
  mutable std::vector<TakeEntry<StretchEfforts>> stretch_efforts_;

  mutable std::mutex cache_mutex_;
  mutable std::vector<CacheEntry> cache_;
  mutable std::vector<std::shared_ptr<FeatureCacheSlot>> feature_caches_;

  // A segment for candidate c of limb l: its Effort and the share of the limb's candidates it
  // outscores as confidence.
  static Segment make_segment(const LimbScore& l, std::size_t c) {
    Segment seg;
    seg.start_frame30 = l.analysis.candidates[c].first;
    seg.end_frame30 = l.analysis.candidates[c].last;
    seg.limb = limb_name(l.limb);
    const auto below = std::lower_bound(l.sorted_score.begin(), l.sorted_score.end(), static_cast<float>(l.score[c]));
    seg.confidence = l.sorted_score.empty()
                         ? 0.0
                         : static_cast<double>(below - l.sorted_score.begin()) / static_cast<double>(l.sorted_score.size());
    seg.has_effort = true;
    std::copy(&l.analysis.ensemble.mean_outputs[c * kEffortOutputCount],
              &l.analysis.ensemble.mean_outputs[(c + 1) * kEffortOutputCount], seg.effort.begin());
    return seg;
  }

  // `behaviours`: behaviour_candidates() for `input`, which gives the chosen ones their Effort.
  std::vector<Segment> decode(const SegmentationInput& input, const std::vector<LimbScore>& limbs,
                              const std::vector<BehaviourCandidate>& behaviours, const MethodParams& params,
                              std::vector<std::vector<Segment>>* per_limb_out) const {
    std::vector<std::vector<Segment>> per_limb(limbs.size());
    std::vector<Segment> out;
    if (param(params, "decoder") >= 0.5) {
      const double threshold = param(params, "select_threshold");
      const double min_peak = activity_gate(limbs, params);
      std::vector<WeightedInterval> intervals;
      std::vector<std::pair<std::size_t, std::size_t>> source;  // (limb, candidate)
      for (std::size_t k = 0; k < limbs.size(); ++k) {
        for (std::size_t c = 0; c < limbs[k].score.size(); ++c) {
          if (limbs[k].peak_speed[c] < min_peak) continue;  // the limb hardly moves: not a motion
          intervals.push_back({limbs[k].analysis.candidates[c].first, limbs[k].analysis.candidates[c].last,
                               limbs[k].score[c] - threshold});
          source.push_back({k, c});
        }
      }
      const std::size_t pairs = intervals.size();
      for (const BehaviourCandidate& b : behaviours) {
        intervals.push_back({b.segment.start_frame30, b.segment.end_frame30, b.score - threshold});
      }
      for (int i : best_interval_set(intervals, static_cast<int>(std::lround(param(params, "decoder_commit_frames"))))) {
        const std::size_t chosen = static_cast<std::size_t>(i);
        if (chosen >= pairs) {
          Segment b = behaviours[chosen - pairs].segment;
          behaviour_effort(input, b);
          out.push_back(b);
          for (std::size_t k = 0; k < limbs.size(); ++k) {
            if (limb_name(limbs[k].limb) == b.limb) per_limb[k].push_back(b);
          }
          continue;
        }
        const auto [k, c] = source[chosen];
        out.push_back(make_segment(limbs[k], c));
        per_limb[k].push_back(out.back());
      }
    } else {
      BoundaryParams bp;
      bp.sigma_frames = static_cast<float>(param(params, "sigma_frames"));
      bp.rise_threshold = static_cast<float>(param(params, "rise_threshold"));
      for (std::size_t k = 0; k < limbs.size(); ++k) {
        const LimbScore& l = limbs[k];
        SegmentBand band(l.analysis.band.frames());
        for (std::size_t c = 0; c < l.score.size(); ++c) {
          band.set(l.analysis.candidates[c].first, l.analysis.candidates[c].last, static_cast<float>(-l.score[c]));
        }
        for (const FrameSpan& span : detect_segments(band, bp)) {
          const auto it = std::find_if(l.analysis.candidates.begin(), l.analysis.candidates.end(),
                                       [&](const CandidateSpan& c) { return c.first == span.first && c.last == span.last; });
          if (it == l.analysis.candidates.end()) continue;
          per_limb[k].push_back(make_segment(l, static_cast<std::size_t>(it - l.analysis.candidates.begin())));
        }
      }
      out = merge_limb_segments(per_limb, param(params, "merge_threshold_s"), 30.0);
    }
    sort_by_span(out);
    if (per_limb_out != nullptr) *per_limb_out = std::move(per_limb);
    return out;
  }
};

}  // namespace

BehaviourOptions lma_behaviour_options() {
  BehaviourOptions options;
  options.half_width_frames = 75;       // 2.5 s
  options.activity_window_frames = 45;  // 1.5 s
  options.type_scale = 1.0;
  options.pair_scale_floor = false;
  options.refine_frames = 60;  // 2 s
  return options;
}

BehaviourOptions lma_behaviour_options(const MethodParams& params) {
  BehaviourOptions options = lma_behaviour_options();
  options.half_width_frames = static_cast<int>(std::lround(param(params, "behaviour_kernel_s") * 30.0));
  options.activity_window_frames = static_cast<int>(std::lround(param(params, "behaviour_window_s") * 30.0));
  options.type_scale = param(params, "behaviour_type_scale");
  options.refine_frames = static_cast<int>(std::lround(param(params, "behaviour_refine_s") * 30.0));
  options.pair_scale_floor = param(params, "behaviour_pair_floor") >= 0.5;
  return options;
}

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

std::unique_ptr<SegmentationMethod> make_lma_method() { return std::make_unique<ScoredLmaMethod>(); }

std::vector<LmaLimbAnalysis> lma_scored_analyses(const SegmentationInput& input, const MethodParams& params,
                                                 std::vector<Segment>* segments) {
  // The shared instance, so that the picture reuses the limb analyses its segmentation cached.
  return static_cast<const ScoredLmaMethod*>(shared_method("lma"))->picture(input, params, segments);
}

std::size_t warm_lma_range_features(const SegmentationInput& input, const MethodParams& params,
                                    const std::atomic<bool>* cancel) {
  return static_cast<const ScoredLmaMethod*>(shared_method("lma"))->warm(input, params, cancel);
}

std::vector<PairSample> lma_pair_samples(const SegmentationInput& input, const MethodParams& params) {
  return static_cast<const ScoredLmaMethod*>(shared_method("lma"))->samples(input, params);
}

PairTermMoments lma_term_moments(const SegmentationInput& input, const MethodParams& params) {
  return static_cast<const ScoredLmaMethod*>(shared_method("lma"))->term_moments(input, params);
}

std::size_t speculate_lma_analyses(const SegmentationInput& input, const MethodParams& params, double reach,
                                   const std::atomic<bool>* cancel) {
  return static_cast<const ScoredLmaMethod*>(shared_method("lma"))->speculate(input, params, reach, cancel);
}

}  // namespace labanseg
