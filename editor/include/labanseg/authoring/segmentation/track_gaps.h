// Long gaps in a take: runs of 30 Hz frames without a valid pose (BodyTracks::valid is 0: a
// mapped role joint was missing, e.g. C3D markers with a negative residual or NaN coordinates
// that the loader could not fill). Downstream every track holds the last valid pose through a
// gap, so a segment across a long one would describe motion nobody captured: `labanseg
// segment` names each long gap in a warning and drops every segment that has a frame inside
// one, and the LMA methods never evaluate a candidate that overlaps one
// (LmaOptions::gaps).
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/shift_ensemble.h"

namespace labanseg {

// Shortest run of invalid frames that counts as a long gap, seconds (15 frames at 30 Hz).
// Shorter runs read as a brief stillness and are left to the method.
constexpr double kLongGapSeconds = 0.5;

struct TrackGap {
  int first30 = 0;       // 30 Hz frames, inclusive
  int last30 = 0;
  int native_first = 0;  // native frames nearest to first30 / last30, 1-based as in the JSON
  int native_last = 0;
  double start_s = 0.0;  // seconds from the take's first frame (first30 / 30)
  double seconds = 0.0;  // duration: (last30 - first30 + 1) / 30
};

// Every maximal run of invalid frames of `tracks` lasting at least `min_seconds`, in order.
// Empty when `valid` is empty (every frame valid).
std::vector<TrackGap> long_gaps(const BodyTracks& tracks, double min_seconds = kLongGapSeconds);

// One line naming the gap, e.g. "gap of 1.00 s without a valid pose at native frames 481-600
// (4.00-5.00 s)".
std::string describe_gap(const TrackGap& gap);

// The gaps as 30 Hz spans (LmaOptions::gaps).
std::vector<CandidateSpan> gap_spans(const std::vector<TrackGap>& gaps);

// True when [first30, last30] has a frame inside one of `gaps` (30 Hz spans, inclusive).
bool overlaps_gap(int first30, int last30, const std::vector<CandidateSpan>& gaps);

// Removes every segment that has a frame inside a gap (rather than clipping it: its Effort and
// confidence were computed over the whole span). Returns how many were removed.
std::size_t drop_segments_in_gaps(std::vector<Segment>& segments, const std::vector<CandidateSpan>& gaps);

}  // namespace labanseg
