// Private to the runtime: the per-frame kinematic signals the feature bank reduces.
//
// Input is a padded, repaired limb track (every frame finite). Derivatives are central
// differences at 30 Hz over that track, reading index-clamped frames beyond its ends (the
// held-pose padding continued), with h = 1/30 s:
//   v(t) = (p(t+1) - p(t-1)) / 2h
//   a(t) = (p(t+1) - 2 p(t) + p(t-1)) / h^2
//   j(t) = (p(t+2) - 2 p(t+1) + 2 p(t-1) - p(t-2)) / 2h^3
// Angles and lengths are differentiated by the same stencils.
#pragma once

#include "feature_bank_catalog.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/span.h"

namespace labanseg::feature_bank_detail {

constexpr double kFramesPerSecond = 30.0;
// Curvature guard (units/s): |v x a| / (|v|^2 + v0^2)^(3/2) stays bounded at rest.
constexpr double kCurvatureRestSpeed = 0.5;

// The 8 points of one frame (FeaturePoint order), body units: proximal, middle, distal, head,
// pelvis, middle - proximal, distal - middle, distal - proximal. `out` holds 8 x 3 doubles.
void frame_points(const LimbFrame& frame, double* out);

// Doubles of scratch compute_signals() needs for `frames` frames.
inline std::size_t signal_scratch_size(int frames) { return 2 * static_cast<std::size_t>(frames); }

// For the N frames of `padded`: `points` (N x kPointCount x 3, as frame_points) and `values`
// (N x kChannelCount, channel order of feature_bank_catalog.h). Both are written whole.
// `scratch` holds signal_scratch_size(N) doubles. No allocation.
void compute_signals(Span<const LimbFrame> padded, double* points, double* values, double* scratch);

}  // namespace labanseg::feature_bank_detail
