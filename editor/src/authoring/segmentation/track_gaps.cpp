#include "labanseg/authoring/segmentation/track_gaps.h"

#include <algorithm>
#include <cstdio>

namespace labanseg {

std::vector<TrackGap> long_gaps(const BodyTracks& tracks, double min_seconds) {
  std::vector<TrackGap> out;
  const int n = static_cast<int>(tracks.valid.size());
  for (int f = 0; f < n;) {
    if (tracks.valid[static_cast<std::size_t>(f)] != 0) {
      ++f;
      continue;
    }
    const int first = f;
    while (f < n && tracks.valid[static_cast<std::size_t>(f)] == 0) ++f;
    TrackGap gap;
    gap.first30 = first;
    gap.last30 = f - 1;
    gap.seconds = (gap.last30 - gap.first30 + 1) / tracks.fps;
    if (gap.seconds < min_seconds - 1e-9) continue;  // 15 frames at 30 Hz are 0.5 s
    gap.native_first = tracks.native_frame(gap.first30) + 1;
    gap.native_last = tracks.native_frame(gap.last30) + 1;
    gap.start_s = tracks.time_s(gap.first30);
    out.push_back(gap);
  }
  return out;
}

std::string describe_gap(const TrackGap& gap) {
  char line[160];
  std::snprintf(line, sizeof line, "gap of %.2f s without a valid pose at native frames %d-%d (%.2f-%.2f s)",
                gap.seconds, gap.native_first, gap.native_last, gap.start_s, gap.start_s + gap.seconds);
  return line;
}

std::vector<CandidateSpan> gap_spans(const std::vector<TrackGap>& gaps) {
  std::vector<CandidateSpan> out;
  out.reserve(gaps.size());
  for (const TrackGap& g : gaps) out.push_back(CandidateSpan{g.first30, g.last30});
  return out;
}

bool overlaps_gap(int first30, int last30, const std::vector<CandidateSpan>& gaps) {
  return std::any_of(gaps.begin(), gaps.end(),
                     [&](const CandidateSpan& g) { return first30 <= g.last && g.first <= last30; });
}

std::size_t drop_segments_in_gaps(std::vector<Segment>& segments, const std::vector<CandidateSpan>& gaps) {
  const std::size_t before = segments.size();
  segments.erase(std::remove_if(segments.begin(), segments.end(),
                                [&](const Segment& s) { return overlaps_gap(s.start_frame30, s.end_frame30, gaps); }),
                 segments.end());
  return before - segments.size();
}

}  // namespace labanseg
