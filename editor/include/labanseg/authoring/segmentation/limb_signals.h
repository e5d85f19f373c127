// Per-limb kinematic signals shared by the per-limb segmentation methods (the baselines and
// the LMA methods' pruned search): which limbs to read, the limb's body-frame track, the end
// effector's speed and its local minima. Frames are 30 Hz classifier frames of BodyTracks.
#pragma once

#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/runtime/limb.h"

namespace labanseg {

// The limbs a method reads for its `limbs` parameter: 2 = both arms (right, left), 4 = arms
// and legs (right arm, left arm, right leg, left leg). Throws InputError for any other value,
// or for 4 when the take has no legs mapped. `arm_param` narrows the arms: 0 both, 1 the right
// arm only, 2 the left arm only (`labanseg segment --arm`).
std::vector<Limb> selected_limbs(const BodyTracks& tracks, double limbs_param,
                                 double arm_param = 0.0);

// The limb's body-frame view of every frame (limb.h: left limbs mirrored to the right).
// Frames that are not `valid` hold the nearest earlier valid frame (the first valid frame for
// leading invalid ones), so a gap reads as stillness rather than as a jump.
std::vector<LimbFrame> limb_frames(const BodyTracks& tracks, Limb limb);

// Speed of the limb's distal joint (wrist or ankle) in body units per second: central
// differences (one-sided at the ends) at `fps`, then the runtime's gaussian_smooth (smoothing.h:
// kernel cut at 3 sigma, renormalised at the ends) with sigma_s * fps frames; the stream
// segmenter smooths its speed with the same code.
std::vector<double> distal_speed(const std::vector<LimbFrame>& frames, double fps, double sigma_s);

// Local minima of `signal`: frames where it stops falling and then rises (a flat bottom
// reports its first frame). The first and last frames are never minima. The runtime's
// LocalMinimaTracker (smoothing.h), which the stream segmenter feeds one frame at a time.
std::vector<int> local_minima(const std::vector<double>& signal);

}  // namespace labanseg
