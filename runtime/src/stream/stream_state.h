// Private to the runtime: the stream segmenter's immutable definition and per-context state
// (stream_segmenter.h). Every buffer is sized when the definition or a context is created;
// push/poll/finish only write into them.
#pragma once

#include <cstdint>
#include <vector>

#include "labanseg/runtime/boundary_detector.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/feature_bank.h"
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
// frame) and the row / column sums of the deviations of the candidates starting / ending there,
// accumulated in the offline decoder's order.
struct Boundary {
  int frame = 0;  // 30 Hz frame of the stream
  bool evaluated = false;
  double start_sum = 0.0;
  int start_count = 0;
  double end_sum = 0.0;
  int end_count = 0;
};

// One evaluated candidate segment [start, end] (30 Hz frames, inclusive).
struct CandidateResult {
  int start = 0, end = 0;
  float deviation = 0.f;
  float mean12[kEffortOutputCount] = {};
};

// A confirmed end whose possible starts' scores are still filling in (late_starts): the starts
// it was already paired with, so that no pair is emitted twice.
constexpr int kMaxStartsPerEnd = 48;  // > (100 - 20) / 2 + 2: minima are >= 2 frames apart
struct OpenEnd {
  int frame = 0;
  int paired = 0;
  int starts[kMaxStartsPerEnd] = {};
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

  int speed_radius = 0;               // Rs, frames
  std::vector<double> speed_kernel;   // 2 Rs + 1 (smoothing.h's gaussian_kernel, double)
  int score_radius = 0;               // R, frames
  std::vector<float> score_kernel;    // 2 R + 1 (smoothing.h's gaussian_kernel, float)
  int feature_lag = 0;                // s + 2: frames after a candidate's end its features need

  // Capacities (elements).
  int frame_capacity = 0;      // limb samples kept (feature windows, speed smoothing)
  int boundary_capacity = 0;   // boundaries kept (candidate starts, start scores)
  int candidate_capacity = 0;  // candidate results kept until their end is decided
  int end_minima_capacity = 0; // confirmed end boundaries kept for pairing
  int open_end_capacity = 0;   // confirmed ends still re-paired (late_starts)
  int start_fill_frames = 0;   // frames after an end until its starts' scores are complete
  int window_frames = 0;       // the longest feature window: 100 + 2 (s + 2) frames
  int max_starts = 0;          // the most starts one end can pair with (minima are >= 2 apart)
  int start_span_frames = 0;   // frames of the start-score scratch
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
  long long next_to_evaluate = 0;  // boundary position
  long long next_to_smooth = 0;    // boundary position whose smoothed end score comes next
  MinimaTracker end_tracker;
  stream_detail::Window<int> end_minima;  // confirmed end boundaries, ascending
  stream_detail::Window<stream_detail::OpenEnd> open_ends;  // ascending frames
  bool has_guess = false;           // end_patience_frames: an end paired before it is decided
  stream_detail::OpenEnd guess;
  stream_detail::Window<stream_detail::CandidateResult> candidates;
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

  // Shift-ensemble scratch (shared by the limbs, one candidate at a time).
  FeatureBank bank;
  std::vector<LimbFrame> window;    // window_frames
  std::vector<float> rows;          // shift_count x U features
  std::vector<float> all_features;  // FeatureBank::feature_count() (evaluate_all_features)
  std::vector<float> outputs;       // shift_count x 12
  std::vector<float> net_scratch;   // shift_rows_scratch_size(model, 1)
  EffortStandardizer standardizer;
  std::vector<double> running_mean, running_m2;
  long long running_count = 0;

  // Decoder scratch.
  std::vector<float> start_scores;  // start_span_frames
  std::vector<int> start_minima;    // boundary_capacity

  // Confidence: the last confidence_window deviations, sorted and in arrival order.
  std::vector<float> confidence_sorted;
  stream_detail::Window<float> confidence_arrivals;

  stream_detail::Window<SegmentEvent> events;
  std::uint32_t next_event_id = 1;
  std::size_t bytes = 0;
};

namespace stream_detail {

// stream_limb.cpp: one 30 Hz frame of one limb (valid = the frame is real, not held), and the
// end of the stream.
void limb_push(StreamContextState& ctx, StreamLimbState& limb, const LimbFrame& frame, bool valid);
void limb_finish(StreamContextState& ctx, StreamLimbState& limb);
void limb_clear(StreamLimbState& limb, const StreamDefinition& def);

// stream_ensemble.cpp: the deviation and mean outputs of the candidates [a, b] of boundary `b`
// for every start a in `starts` (ascending), into the limb's candidate window and the
// boundaries' sums. Frames [window_first, window_last] of the limb must be held.
void evaluate_boundary(StreamContextState& ctx, StreamLimbState& limb, long long boundary);
// Confidence of a deviation among the recent candidates, and recording one.
float deviation_rank(const StreamContextState& ctx, float deviation);
void record_deviation(StreamContextState& ctx, float deviation);

// stream_segmenter.cpp: queues an event for candidate [start, end] of `limb`.
void emit_event(StreamContextState& ctx, const StreamLimbState& limb,
                const CandidateResult& candidate);

}  // namespace stream_detail
}  // namespace labanseg
