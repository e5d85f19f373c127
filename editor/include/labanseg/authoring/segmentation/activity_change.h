// Where the take's activity changes: a whole-body novelty curve over 30 Hz frames and its peaks.
// A boundary between two activities that flow into each other (a wave that becomes a bow, a walk
// that becomes a guiding gesture) need not be a pause, so the speed minima the pruned search
// reads miss it; what changes there is the posture and motion the body repeats. The curve is
// Foote's (2000) checkerboard novelty over the frames' self-similarity, as Krüger et al. (2017)
// read behaviours from pose self-similarity: high where the frames before a point are alike,
// the frames after it are alike, and the two sides differ.
#pragma once

#include <vector>

#include "labanseg/authoring/io/body_tracks.h"

namespace labanseg {

// One descriptor per 30 Hz frame: the end effectors (wrists, elbows, head, and ankles and knees
// when the legs are mapped) relative to the pelvis in the body frame (body units), their velocity
// times kDescriptorVelocityS (body units), and the pelvis's horizontal travel speed in the world
// times the same (body units). Frames outside `valid` hold the nearest earlier valid frame.
struct PoseDescriptors {
  int dimension = 0;
  std::vector<float> values;  // frame-major: frames x dimension
  int frames() const { return dimension > 0 ? static_cast<int>(values.size()) / dimension : 0; }
};
constexpr double kDescriptorVelocityS = 0.3;  // s: weight of velocity against position
PoseDescriptors pose_descriptors(const BodyTracks& tracks);

// Euclidean distance between the descriptors of frames a and b (units of the descriptors).
double descriptor_distance(const PoseDescriptors& descriptors, int a, int b);

// What the body repeats around each frame: the mean and the standard deviation of every
// descriptor dimension over the `window_frames` frames centred on it (clipped at the take's
// ends), so that a repeated oscillation (jumping jacks, waving) reads as one steady activity
// rather than as poses that alternate. Dimension twice the input's.
PoseDescriptors activity_descriptors(const PoseDescriptors& descriptors, int window_frames);

// Novelty per 30 Hz frame, in [0, 1] of the kernel's largest possible response (0 at the take's
// first and last `half_width_frames`). The kernel is a Gaussian-tapered checkerboard of
// half-width `half_width_frames` (frames before against frames after); similarity is
// exp(-distance / median distance), the median over frame pairs closer than the kernel.
std::vector<double> activity_novelty(const PoseDescriptors& descriptors, int half_width_frames);

// Local maxima of `novelty` at or above `fraction` of its largest value, strongest first kept
// when two lie closer than `min_gap_frames`; in frame order.
std::vector<int> novelty_peaks(const std::vector<double>& novelty, double fraction, int min_gap_frames);

}  // namespace labanseg
