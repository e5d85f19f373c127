// The kinematic feature bank (paper 4.1, Fig. 1; DESIGN.md method steps 4 and 11).
//
// Features are permutations of: point of a limb (joint or bone vector) x kinematic signal
// (position, velocity, acceleration, jerk, speed, curvature, displacement from the segment
// start, deviation from the straight start-end path, ...) x component (x, y, z, magnitude) x
// temporal weighting over the segment (uniform, falling, rising, middle, edges) x reduction
// (mean, sum, std, max, min). feature_count() says how many (4,456); feature_name(i) and
// feature_spec(i) describe each one; docs/features.md lists them with the reasoning.
//
// Frames are 30 Hz classifier frames. A range [first, last] is inclusive. Ranges may reach
// up to `pad_frames` outside the track: outside frames hold the first/last pose (the
// isolated-clip padding of the shift ensemble, DESIGN.md step 8).
//
// Definitions (u = (t - first) / (last - first) in [0, 1]):
// - weights: uniform 1, falling 1-u, rising u, middle 1-|2u-1|, edges |2u-1|; when every
//   weight is 0 (the middle weighting of a 2-frame range) the uniform weighting is used.
// - mean = sum(w s) / sum(w); sum = sum(w s) / 30 (an integral over seconds); std = the
//   weighted standard deviation sqrt(sum(w (s - mean)^2) / sum(w)), reported as 0 when the
//   variance is below the rounding of its one-pass computation (docs/features.md, Numerics).
// - max/min read the frames whose weight is >= 0.5 (uniform: all; falling: the first half;
//   rising: the second half; middle: u in [1/4, 3/4]; edges: the outer quarters), unweighted.
// - derivatives are central differences at 30 Hz (units per second^k) over the padded track,
//   holding the end frames beyond it.
//
// Cost: prepare() is O(frames) and allocates (about 12 KB per padded frame). evaluate() and
// evaluate_selected() do not allocate; every feature is O(1) (prefix sums and block range-
// extremum tables) except the 16 whose feature_scans_range() is true (maximum displacement
// and maximum path deviation), which are O(last - first).
//
// Thread safety: a prepared bank is immutable; evaluate() may run concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "labanseg/runtime/large_page_allocator.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

// The point of the limb whose motion a feature reads (body frame, body-scale units).
enum class FeaturePoint : std::uint8_t {
  kProximal,   // shoulder / hip
  kMiddle,     // elbow / knee
  kDistal,     // wrist / ankle (the end effector)
  kHead,       // context joint
  kPelvis,     // context joint
  kUpperBone,  // vector middle - proximal (upper arm / thigh): its orientation
  kLowerBone,  // vector distal - middle (forearm / shank)
  kReach,      // vector distal - proximal
  kLimb,       // limb-level scalar signals (angles, distances), no single point
  kCount
};

enum class FeatureSignal : std::uint8_t {
  // Per point (kProximal .. kReach):
  kPosition,       // body units
  kVelocity,       // units/s (magnitude = speed)
  kAcceleration,   // units/s^2
  kJerk,           // units/s^3
  kCurvature,      // |v x a| / (|v|^2 + v0^2)^(3/2), 1/units; v0 = 0.5 units/s guards rest
  kKinetic,        // |v|^2, (units/s)^2: kinetic energy per unit mass, times 2
  kDisplacement,   // p(t) - p(first), units (range dependent)
  kPathDeviation,  // distance of p(t) from the line p(first) -> p(last), units (range dependent)
  // Limb level (kLimb):
  kMiddleAngle,                // angle at the middle joint, radians (pi = straight limb)
  kMiddleAngularVelocity,      // d/dt of kMiddleAngle, rad/s (positive = extending)
  kMiddleAngularAcceleration,  // rad/s^2
  kExtensionVelocity,          // d/dt |distal - proximal|, units/s (positive = reaching out)
  kDistalAngularSpeed,         // |r x dr/dt| / |r|^2 with r = distal - proximal, rad/s
  kReachElevation,             // angle of r above the horizontal plane, radians
  kDistalHeadDistance,         // |distal - head|, units
  kDistalPelvisDistance,       // |distal - pelvis|, units
  kCount
};

// x, y, z are body-frame axes: +X the body's left, +Y up, +Z forward.
enum class FeatureComponent : std::uint8_t {
  kX,
  kY,
  kZ,
  kMagnitude,  // Euclidean norm of the vector
  kValue,      // a scalar signal
  kSquared,    // the squared distance (displacement, path deviation): O(1) from moments
  kCount
};

enum class FeatureWeighting : std::uint8_t { kUniform, kFalling, kRising, kMiddle, kEdges, kCount };
enum class FeatureReduction : std::uint8_t { kMean, kSum, kStd, kMax, kMin, kCount };

// What feature i is. Every (point, signal, component, weighting, reduction) appears once.
struct FeatureSpec {
  FeaturePoint point = FeaturePoint::kDistal;
  FeatureSignal signal = FeatureSignal::kPosition;
  FeatureComponent component = FeatureComponent::kX;
  FeatureWeighting weighting = FeatureWeighting::kUniform;
  FeatureReduction reduction = FeatureReduction::kMean;
};

// Lower-case names as feature_name() joins them, e.g. "distal", "velocity", "magnitude".
const char* feature_point_name(FeaturePoint point);
const char* feature_signal_name(FeatureSignal signal);
const char* feature_component_name(FeatureComponent component);
const char* feature_weighting_name(FeatureWeighting weighting);
const char* feature_reduction_name(FeatureReduction reduction);

// A fixed list of bank features grouped once for repeated evaluation (the segmentation search
// evaluates the same few hundred features on tens of thousands of ranges): the features of one
// signal channel share its prefix-sum lookups, the extrema of one window share its block
// arithmetic, the squared-distance features of one point share their moments. Built once per
// model (allocates); FeatureBank::evaluate_plan() then writes bitwise the values that
// evaluate_selected() writes for the same list. Immutable after build(); thread-safe to share.
class FeaturePlan {
 public:
  // Groups `feature_indices` (bank indices, any order, repeats allowed): out[k] of
  // evaluate_plan() is feature feature_indices[k]. kInvalidArgument (plan left empty) for an
  // index out of range.
  Status build(Span<const int> feature_indices);
  // How many values evaluate_plan() writes (feature_indices.size() of build()).
  std::size_t size() const { return size_; }

 private:
  friend class FeatureBank;
  // Encoded groups, laid out by feature_bank.cpp ([SECTION] Evaluation plans).
  std::vector<std::int32_t> moments_;  // per channel: its weighted moments
  std::vector<std::int32_t> extrema_;  // per window: channel maxima/minima
  std::vector<std::int32_t> points_;   // per point: range-dependent features
  std::vector<std::int32_t> copies_;   // (from, to) output pairs of repeated indices
  std::size_t size_ = 0;
};

class FeatureBank {
 public:
  // Refused above these (prepare() returns kInvalidArgument): 15 minutes at 30 Hz (about
  // 360 MB of tables; prepare longer takes in windows), and 10 s of padding on each side.
  static constexpr int kMaxTrackFrames = 27000;
  static constexpr int kMaxPadFrames = 300;

  // Number of features every evaluate() writes; fixed for a build of the library (4,456).
  static int feature_count();
  // A readable unique name "point.signal.component.weighting.reduction", e.g.
  // "distal.velocity.magnitude.falling.mean". Empty for an index out of range.
  static std::string feature_name(int index);
  // The parts of feature `index`; a default FeatureSpec for an index out of range.
  static FeatureSpec feature_spec(int index);
  // Index of the feature called `name`, or -1.
  static int find_feature(std::string_view name);
  // True for the few features that cost O(last - first) instead of O(1).
  static bool feature_scans_range(int index);

  // Precomputes per-frame signals, prefix sums and range-extremum tables of `track` (30 Hz),
  // padded by `pad_frames` held frames on each side. A frame with a non-finite coordinate, or
  // one beyond +-1e4 body units, is replaced by the previous valid frame (the first valid one
  // for leading invalid frames), so one bad sample cannot poison the prefix sums. Returns
  // kInvalidArgument, leaving the bank empty, when the track is empty, has no valid frame, is
  // longer than kMaxTrackFrames, or pad_frames is outside [0, kMaxPadFrames]. The bank keeps no
  // reference to `track`. Storage is reused: prepare() allocates only when the padded track is
  // longer than every track this bank prepared before, so a bank re-prepared on bounded
  // windows (the stream segmenter) stops allocating after its first, largest window.
  Status prepare(Span<const LimbFrame> track, int pad_frames);

  // Features of frames [first, last] (inclusive, 30 Hz, may reach pad_frames outside the
  // track) into `out` (size feature_count()). Returns kInvalidArgument for a range that is
  // empty, shorter than 2 frames or beyond the padding, or a wrong-sized `out`. No allocation.
  Status evaluate(int first, int last, Span<float> out) const;

  // Only the features `feature_indices` of [first, last], out[k] = feature feature_indices[k]
  // (the segmentation search reads the selected few hundred). Same failure modes as
  // evaluate(), plus kInvalidArgument for an index out of range or out.size() !=
  // feature_indices.size(); nothing is written on failure. No allocation.
  Status evaluate_selected(int first, int last, Span<const int> feature_indices,
                           Span<float> out) const;

  // The features of `plan` for [first, last] into `out` (size plan.size()), bitwise equal to
  // evaluate_selected() with the plan's indices and several times faster. Same failure modes
  // as evaluate() (kInvalidArgument also for out.size() != plan.size()). No allocation.
  Status evaluate_plan(int first, int last, const FeaturePlan& plan, Span<float> out) const;

  int frame_count() const { return frame_count_; }
  int pad_frames() const { return pad_frames_; }

 private:
  bool range_ok(int first, int last) const;

  int frame_count_ = 0;
  int pad_frames_ = 0;
  // Implementation state, laid out by feature_bank.cpp (see runtime/src/feature_bank_*.h). The
  // big tables use huge pages where the system offers them (large_page_allocator.h).
  using Table = std::vector<double, detail::LargePageAllocator<double>>;
  Table storage_;                // range-extremum tables, frame-major
  Table sums_;                   // prefix sums of signals, t*signals, squares, cross moments
  std::vector<double> points_;   // per padded frame, the 8 points' positions (units)
  std::vector<double> offsets_;  // per signal channel, the value subtracted before summing
  // Scratch of prepare(), kept so that re-preparing does not allocate.
  std::vector<LimbFrame> padded_;
  Table values_;                // per padded frame, every channel's value
  std::vector<double> signal_scratch_;
};

}  // namespace labanseg
