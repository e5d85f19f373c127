// From a take to what the method reads: role positions resampled to 30 Hz and normalised to
// the body frame (DESIGN.md method steps 1-3). Offline it uses the runtime's own resampler
// and normalisation, so an offline take and a live stream of it see the same frames.
#pragma once

#include <cstdint>
#include <vector>

#include "labanseg/authoring/io/take.h"
#include "labanseg/runtime/body_frame.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/role_pose.h"

namespace labanseg {

struct BodyTracks {
  double fps = 30.0;         // frames per second of `world` and `body` (the classifier rate)
  double native_fps = 0.0;   // the take's rate
  int native_frame_count = 0;
  float body_scale_m = 0.f;  // metres per body unit (median of the stable bone lengths)
  bool legs_mapped = false;
  std::vector<RolePose> world;  // metres, Y up, one per 30 Hz frame
  std::vector<RolePose> body;   // body frame, body-scale units
  // 1 where every mapped role joint was present at both native frames interpolated from.
  std::vector<std::uint8_t> valid;

  int frame_count() const { return static_cast<int>(body.size()); }
  // Seconds of 30 Hz frame `f` from the take's first frame.
  double time_s(int f) const { return f / fps; }
  // Native frame (0-based, rounded) nearest to 30 Hz frame `f`.
  int native_frame(int f) const;
};

// Role positions (mean of each role's joints) at one native frame; `present` is false when a
// contributing joint is in a gap.
RolePose role_pose_at(const Take& take, const WorldTracks& world, const RoleMap& roles, int frame,
                      bool* present = nullptr);

// Resamples and normalises. Throws InputError when a required role is missing or no frame
// gives a body scale.
BodyTracks make_body_tracks(const Take& take, const RoleMap& roles,
                            FacingSource facing = FacingSource::kHipsIfMapped);

// The limb's track (runtime limb.h's limb_track over every 30 Hz body-frame pose: mirrored to the
// right for a left limb), frames outside `valid` as they are. Effort clips are read this way;
// segmentation reads limb_frames() (limb_signals.h), which holds those frames still.
std::vector<LimbFrame> limb_track_of(const BodyTracks& tracks, Limb limb);

}  // namespace labanseg
