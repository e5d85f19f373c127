// Private to the runtime: the stream segmenter's immutable definition and per-context state
// (stream_segmenter.h). Every buffer is sized when the definition or a context is created;
// push/poll/finish only write into them.
#pragma once

#include <cstdint>
#include <vector>

#include "labanseg/runtime/boundary_detector.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/feature_bank.h"
#include "labanseg/runtime/interval_decoder.h"
#include "labanseg/runtime/pair_terms.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/pose_resampler.h"
#include "labanseg/runtime/segment_event.h"
#include "labanseg/runtime/smoothing.h"
#include "labanseg/runtime/stream_segmenter.h"

namespace labanseg {
namespace stream_detail {

// A fixed-capacity queue addressed by absolute position: push_back() appends (dropping the
// oldest element when full); [first(), end()) are the positions still held.
template <typename T>
class Window {
 public:
  void allocate(std::size_t capacity) {
    data_.assign(capacity, T{});
    first_ = end_ = 0;
  }
  void clear() { first_ = end_ = 0; }
  std::size_t capacity() const { return data_.size(); }
  long long first() const { return first_; }
  long long end() const { return end_; }
  long long size() const { return end_ - first_; }
  bool empty() const { return end_ == first_; }
  bool holds(long long position) const { return position >= first_ && position < end_; }
  T& operator[](long long position) { return data_[slot(position)]; }
  const T& operator[](long long position) const { return data_[slot(position)]; }
  T& back() { return (*this)[end_ - 1]; }
  // Appends and returns the new element (value-initialised).
  T& push_back() {
    if (end_ - first_ == static_cast<long long>(data_.size())) ++first_;
    T& slot_ref = data_[slot(end_++)];
    slot_ref = T{};
    return slot_ref;
  }
  void pop_front() {
    if (first_ < end_) ++first_;
  }

 private:
  std::size_t slot(long long position) const {
    return static_cast<std::size_t>(position % static_cast<long long>(data_.size()));
  }
  std::vector<T> data_;
  long long first_ = 0, end_ = 0;
};

// One 30 Hz frame of a limb: the body-frame limb pose, the end effector's raw speed
// (central differences, body units/s) and its Gaussian-smoothed speed.
struct LimbSample {
  LimbFrame frame;
  double raw_speed = 0.0;
  double smooth_speed = 0.0;
};

// A candidate boundary (a speed minimum below the threshold, or the stream's first or last
// frame) and how far the evaluation of the candidates ending there got.
struct Boundary {
  int frame = 0;              // 30 Hz frame of the stream
  // Its evaluation, one step at a time (ranges_per_second): 0 not begun; 1 starts and window
  // set, the bank prepared; 2 the Effort window before done; 3 after_short done; 4 the earlier
  // boundaries' `after` windows this window holds done: candidates.
  int stage = 0;
  bool usable = false;        // the window fits: its candidates can be evaluated
  long long next_start = 0;   // boundary position of the next start to evaluate
  long long last_start = -1;  // inclusive
  int w0 = 0, frames = 0;     // the feature window: stream frames [w0, w0 + frames)
  int after_last = 0;         // the Effort window after: [frame + 1, after_last]
  // The Effort of the windows around it (NaN first output: none): before = [f - W, f - 1];
  // after = [f + 1, f + W], offline's, computed once its frames are in (after_done), for the
  // candidates that start at or pass over it; after_short = [f + 1, f + A], for the candidates
  // that end at it (StreamOptions::effort_after_frames; = after when A = W). change and
  // change_short: C = |before - after|_1 with each (NaN when a window is missing).
  float before[kEffortOutputCount] = {};
  float after[kEffortOutputCount] = {};
  float after_short[kEffortOutputCount] = {};
  double change = 0.0, change_short = 0.0;
  bool after_done = false;
  long long next_after = 0;   // stage 2: the next earlier boundary whose `after` it computes
};

// One scored candidate segment [start, end] (30 Hz frames, inclusive) of limb `limb_index`.
struct ScoredCandidate {
  int limb_index = 0;
  int start = 0, end = 0;
  float deviation = 0.f;
  float mean12[kEffortOutputCount] = {};
  double score = 0.0;    // pair score minus select_threshold
  float confidence = 0.f;  // share of the candidates scored before it (and it) that it outscores
  bool eligible = false; // reaches min_peak_speed
};

// A boundary whose candidates wait for evaluation (ranges_per_second), in the order they
// became ready.
struct QueuedBoundary {
  int limb_index = 0;
  long long position = 0;  // in the limb's boundary window
};

// The standardiser of the nets' inputs: the model's training statistics, or (kRunning) a
// running mean and spread of the unshifted windows' raw features (Welford, double), used once
// `warmup` rows were seen (EffortStandardizer::compute's population std and min_std rule).
struct RunningStandardizer {
  EffortStandardizer standardizer;
  std::vector<double> mean, m2;
  long long count = 0;

  Status reset(const EffortModel& model) {
    mean.assign(static_cast<std::size_t>(model.input_count()), 0.0);
    m2.assign(static_cast<std::size_t>(model.input_count()), 0.0);
    count = 0;
    return standardizer.set(model.training_mean(), model.training_std());
  }
  void add(const float* unshifted, long long warmup);
  std::size_t bytes() const { return 2 * (mean.capacity() * sizeof(double)) + 2 * standardizer.mean.capacity() * sizeof(float); }
};

// The shift ensemble of one range in progress (StreamOptions::ranges_per_second): its shifted
// ranges' features are computed `next` onwards.
struct EnsembleJob {
  bool active = false;
  int a = 0, b = 0;  // 30 Hz stream frames, inclusive
  int next = 0;      // shift index
  bool failed = false;
};

// A motion a track (a limb's decoder, or the body's) has announced with `started` and not yet
// ended or cancelled.
struct OpenMotion {
  bool open = false;
  std::uint32_t id = 0;
  int limb_index = 0;
  int start = 0;   // the boundary it left from (30 Hz frame)
  int active = 0;  // the frame its speed reached the gate
  // Activity that began while this motion was open (-1: none): the next motion, announced once
  // this one ends.
  int pending = -1;
  int pending_limb = 0;
};

}  // namespace stream_detail

struct StreamDefinition {
  const EffortModel* model = nullptr;
  StreamOptions options;
  RoleMap roles;
  int joint_count = 0;
  double native_fps = 0.0;
  bool legs_mapped = false;
  int limb_count = 0;
  Limb limbs[kLimbCount] = {};

  int max_shift = 0;             // s, 30 Hz frames
  int shift_count = 0;           // (2s + 1)^2
  int input_count = 0;           // U
  std::vector<int> features;     // the model's bank feature indices
  // Read all bank features of a range and pick the model's (bitwise the same values as
  // evaluate_selected): cheaper once the model reads more than about 1 feature in 12.
  bool evaluate_all_features = false;
  std::vector<std::int32_t> row_index;  // 0 .. shift_count - 1
  bool running_standardizer = false;
  PairWeights weights{};              // the options' with the Effort-window terms off

  int speed_radius = 0;               // Rs, frames
  std::vector<double> speed_kernel;   // 2 Rs + 1 (smoothing.h's gaussian_kernel, double)
  int feature_lag = 0;                // s + 2: frames after a candidate's end its features need
  int ready_lag = 0;                  // feature_lag + effort_after_frames: frames after a boundary
                                      // before its candidates can be scored
  int effort_window = 0;              // W (0: no Effort windows)
  int effort_after = 0;               // A
  int effort_shortest = 0;            // the shortest window used, max(2 s + 2, (W + 1) / 2)

  // Capacities (elements).
  int frame_capacity = 0;      // limb samples kept (feature windows, speed smoothing)
  int boundary_capacity = 0;   // boundaries kept (candidate starts)
  int candidate_capacity = 0;  // a limb's scored candidates kept for its decoders
  int decoder_frames = 0;      // frames an IntervalDecoder keeps behind its frontier
  int window_frames = 0;       // the longest feature window: 100 + W + A + 2 (s + 2) frames
  int max_starts = 0;          // the most starts one end can pair with (minima are >= 2 apart)
  int max_ticks_per_push = 0;
};

// Per limb: the causal pipeline's state.
struct StreamLimbState {
  Limb limb = Limb::kRightArm;
  stream_detail::Window<stream_detail::LimbSample> samples;  // position = 30 Hz frame
  long long frame_count = 0;   // frames pushed in this stream
  long long raw_count = 0;     // raw speeds known (frames 0 .. raw_count - 1)
  long long smooth_count = 0;  // smoothed speeds known
  // local_minima() of the smoothed speed, one sample at a time (smoothing.h).
  LocalMinimaTracker speed_minima;
  stream_detail::Window<stream_detail::Boundary> boundaries;  // ascending frames
  long long next_to_queue = 0;     // boundary position
  long long next_to_evaluate = 0;  // boundary position: the first whose candidates are not all scored
  // Scored candidates, ascending ends (ties: ascending starts); positions in ctx.scored.
  stream_detail::Window<long long> candidates;
  long long limb_cursor = 0;   // candidates window position: the next for the limb's decoder
  long long body_cursor = 0;   // the next for the body decoder
  IntervalDecoder decoder;     // SegmentStream::kLimb
  long long decoded = -1;      // frames closed in `decoder`
  bool finished = false;       // the stream's last frame is in (limb_finish)
  bool above_gate = false;     // the smoothed speed is at or above min_peak_speed
  bool boundary_since_crossing = true;  // a boundary came after the last gate crossing
  // Frames where the smoothed speed reached the gate from below, ascending; the decoders
  // announce them (`started`) as they close those frames, so that events do not depend on
  // when the work ran (ranges_per_second).
  stream_detail::Window<int> crossings;
  long long limb_crossing = 0, body_crossing = 0;  // the next for each decoder
  stream_detail::OpenMotion motion;  // the limb track's
};

struct StreamContextState {
  const StreamDefinition* definition = nullptr;
  StreamStats stats;
  double now_s = 0.0;  // timestamp of the push being processed

  // Clock. The context's first accepted timestamp numbers every event's frames.
  bool has_first = false;
  double first_s = 0.0;
  // The current stream (from the first push, or from the last restart).
  bool active = false;
  double stream_t0 = 0.0;     // its first timestamp: 30 Hz tick k is at stream_t0 + k / 30
  double last_s = 0.0;        // last accepted timestamp
  double budget = 0.0;        // shifted ranges this push may compute (ranges_per_second x dt), carried
  long long tick_count = 0;   // 30 Hz ticks the resampler produced in this stream
  long long tick_base = 0;    // tick of the limbs' frame 0 (ticks lost while fixing the scale)
  PoseResampler resampler;
  std::vector<RolePose> ticks;  // max_ticks_per_push
  RolePose held_world{};        // last good role pose
  bool have_held = false;
  bool previous_valid = true;

  // Body frame.
  bool scale_fixed = false;
  float scale = 0.f;
  float angle = 0.f;
  std::vector<RolePose> warm_world;      // scale_frames ticks waiting for the scale
  std::vector<std::uint8_t> warm_valid;
  std::vector<float> warm_scratch;
  int warm_count = 0;

  StreamLimbState limbs[kLimbCount];
  // The pelvis' world travel (distal = pelvis / body scale), through the limbs' speed code, and
  // per frame the whole body's speed: the fastest of the limbs' end effectors and the pelvis.
  StreamLimbState pelvis;
  stream_detail::Window<double> body_speed;  // position = 30 Hz frame

  // Shift-ensemble scratch (shared by the limbs, one candidate at a time).
  FeatureBank bank;
  int bank_limb = -1;               // the bank holds this limb's frames from bank_w0 (-1: none)
  int bank_w0 = 0, bank_frames = 0;
  std::vector<LimbFrame> window;    // window_frames
  std::vector<float> rows;          // shift_count x U features
  std::vector<float> all_features;  // FeatureBank::feature_count() (evaluate_all_features)
  std::vector<float> outputs;       // shift_count x 12
  std::vector<float> net_scratch;   // shift_rows_scratch_size(model, 1)
  stream_detail::EnsembleJob job;   // the range whose features are in progress
  // The nets' input standardisation: candidates over candidates, Effort windows over windows
  // (a separate ensemble call offline). One running estimate over every limb's: offline runs
  // each limb's ensemble alone, but per-limb running estimates start too noisy (measured in
  // docs/runtime.md: PERFORM chains 59.0 % of offline segments matched, 70.5 % pooled).
  stream_detail::RunningStandardizer candidate_inputs, window_inputs;


  // Scoring and decoding.
  PairTermMoments moments;                               // every limb's candidates
  stream_detail::Window<stream_detail::ScoredCandidate> scored;
  stream_detail::Window<stream_detail::QueuedBoundary> queue;
  IntervalDecoder body_decoder;                          // SegmentStream::kBody
  long long body_decoded = -1;
  stream_detail::OpenMotion body_motion;
  std::vector<long long> gather;                         // candidates ending at one frame, all limbs
  std::vector<DecodedInterval> committed;                // decoder output scratch
  std::uint32_t next_motion_id = 1;

  // Confidence: the last confidence_window scores (negated), sorted and in arrival order.
  std::vector<float> confidence_sorted;
  stream_detail::Window<float> confidence_arrivals;

  stream_detail::Window<SegmentEvent> events;
  std::uint32_t next_event_id = 1;
  std::size_t bytes = 0;
};

namespace stream_detail {

// stream_limb.cpp: one 30 Hz frame of one limb (valid = the frame is real, not held): its
// speed, minima and boundaries; the end of the stream.
void limb_push(StreamContextState& ctx, StreamLimbState& limb, const LimbFrame& frame, bool valid);
void limb_finish(StreamContextState& ctx, StreamLimbState& limb);
void limb_clear(StreamLimbState& limb, const StreamDefinition& def);
// The pelvis' travel (ctx.pelvis): speeds only.
void pelvis_push(StreamContextState& ctx, const LimbFrame& frame, bool valid);
void pelvis_finish(StreamContextState& ctx);
// Frames whose candidacy and candidates are decided: [0, decided_frontier()].
long long decided_frontier(const StreamDefinition& def, const StreamLimbState& limb);
// Boundaries whose frames are all in go to the evaluation queue (all: at the stream's end).
void queue_ready_boundaries(StreamContextState& ctx, int limb_index, bool all);

// stream_ensemble.cpp: works through the queued boundaries (the first first) for up to
// `budget` shifted ranges (budget < 0: all; what is left of it on return), candidates scored
// into ctx.scored and the limbs' candidate windows.
void evaluate_queue(StreamContextState& ctx, long long& budget);
// Confidence of a score among the recent candidates', and recording one.
float score_rank(const StreamContextState& ctx, double score);
void record_score(StreamContextState& ctx, double score);

// stream_decoder.cpp: the decoders advance to what the scored candidates decide (finishing:
// the stream ended, everything is committed).
void decode(StreamContextState& ctx, bool finishing);
void decoders_clear(StreamContextState& ctx);
// The decoders announce the gate crossings of the frames they close (stream_decoder.cpp).

// stream_segmenter.cpp: queues an event (filled but for id, times and frames) spanning 30 Hz
// stream frames [start, end].
void emit_event(StreamContextState& ctx, SegmentEvent& event, int start, int end);

}  // namespace stream_detail
}  // namespace labanseg
