// Private to the runtime: the feature bank's list of permutations and its signal channels.
//
// A *channel* is one per-frame scalar signal whose weighted moments come from prefix sums and
// whose window extrema come from range-extremum tables: per point (proximal .. reach) 18 slots
// (position, velocity, acceleration, jerk as x, y, z, magnitude; curvature; kinetic), then 8
// limb-level signals. Every channel gets 5 weightings x 5 reductions = 25 features. Each point
// also gets 82 range-dependent features (displacement from the start, deviation from the
// start-end chord) computed from its position channels, their cross moments and the raw
// positions.
//
// Catalogue order (feature index order, and the order evaluate() writes):
//   for each point (8): its 18 channels x [weighting x reduction], then its 82 range features
//   then the 8 limb channels x [weighting x reduction].
#pragma once

#include <cstdint>
#include <vector>

#include "labanseg/runtime/feature_bank.h"

namespace labanseg::feature_bank_detail {

constexpr int kPointCount = 8;  // FeaturePoint::kProximal .. FeaturePoint::kReach
constexpr int kPointChannels = 18;
constexpr int kLimbChannels = 8;
constexpr int kChannelCount = kPointCount * kPointChannels + kLimbChannels;  // 152
constexpr int kWeightingCount = static_cast<int>(FeatureWeighting::kCount);  // 5
constexpr int kFeaturesPerChannel = 5 * kWeightingCount;                     // 25
// Range features per point: displacement x/y/z (mean, sum, max, min) x 5 weightings = 60,
// displacement squared (mean, sum) x 5 = 10, max displacement 1, path deviation squared
// (mean, sum) x 5 = 10, max path deviation 1.
constexpr int kRangeFeaturesPerPoint = 82;
constexpr int kFeaturesPerPoint = kPointChannels * kFeaturesPerChannel + kRangeFeaturesPerPoint;
constexpr int kFeatureCount = kPointCount * kFeaturesPerPoint + kLimbChannels * kFeaturesPerChannel;
static_assert(kFeatureCount == 4456, "docs/features.md states the count");

// Slots of a point's channels: position x,y,z,|p| = 0..3, velocity 4..7, acceleration 8..11,
// jerk 12..15, curvature 16, kinetic 17.
constexpr int kPositionSlot = 0;
constexpr int kVelocitySlot = 4;
constexpr int kAccelerationSlot = 8;
constexpr int kJerkSlot = 12;
constexpr int kCurvatureSlot = 16;
constexpr int kKineticSlot = 17;
constexpr int point_channel(int point, int slot) {
  return point * kPointChannels + slot;
}
constexpr int limb_channel(int k) {
  return kPointCount * kPointChannels + k;
}

// How a feature is computed.
enum class FeatureKind : std::uint8_t {
  kMoment,                // mean / sum / std of `channel` under the weighting
  kExtremum,              // max / min of `channel` over the weighting's window
  kDisplacement,          // mean / sum of p_axis(t) - p_axis(first) of `point`
  kDisplacementExtremum,  // max / min of p_axis(t) - p_axis(first) over the window
  kDisplacementSquared,   // mean / sum of |p(t) - p(first)|^2
  kDeviationSquared,      // mean / sum of the squared distance from the chord
  kDisplacementMax,       // max |p(t) - p(first)|, uniform (scans the range)
  kDeviationMax,          // max distance from the chord, uniform (scans the range)
};

struct CatalogEntry {
  FeatureSpec spec;
  FeatureKind kind = FeatureKind::kMoment;
  std::int16_t channel = 0;  // kMoment, kExtremum
  std::int8_t point = 0;     // range kinds
  std::int8_t axis = 0;      // kDisplacement, kDisplacementExtremum: 0, 1, 2
};

// All features in index order; built on first use (prepare() calls it, so evaluate() never
// allocates).
const std::vector<CatalogEntry>& feature_catalog();

}  // namespace labanseg::feature_bank_detail
