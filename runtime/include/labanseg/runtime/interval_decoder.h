// The `lma` decoder (issue 6 "a global decoder"; issue 20 "the same decisions as offline"): the
// set of non-overlapping candidate segments with the largest total weight (weighted interval
// scheduling), decided frame by frame so that a stream can commit to it as it goes. Offline
// (`labanseg segment`, editor: authoring/segmentation/interval_decoder.h) feeds a whole take
// and finishes; the stream segmenter feeds each frame's candidates once they are scored and
// commits what lies far enough behind its frontier.
//
// Two intervals [a, b], [c, d] (30 Hz frames, inclusive) are compatible when b <= c or d <= a:
// back-to-back motions share the boundary frame between them. Only weights > 0 are chosen.
//
// The dynamic programme: V(f) = the best total over intervals ending <= f (and starting at or
// after the floor, the end of the last committed interval); V(f) = max(V(f - 1), V(a) + w) over
// the intervals [a, f], taken in the order they were added, a strictly larger total winning
// (ties keep the set without the later-ending interval). The best set is the traceback from
// the frontier. commit(horizon) reports the intervals of that set ending <= horizon, oldest
// first, and never reconsiders them: later intervals must start at or after the last one's end.
// With no commit before finish() the result is the offline optimum exactly.
//
// Memory: fixed at allocate(); add/close/commit/finish never allocate. Frames older than
// `frame_capacity` behind the frontier are forgotten (the floor moves up: intervals starting
// before it can no longer be chosen); size it >= the longest interval + the commit delay.
#pragma once

#include <cstdint>
#include <vector>

#include "labanseg/runtime/status.h"

namespace labanseg {

struct DecodedInterval {
  int first = 0, last = 0;  // 30 Hz frames, inclusive
  double weight = 0.0;
  std::uint32_t tag = 0;    // the caller's
};

class IntervalDecoder {
 public:
  // Room for `frame_capacity` frames behind the frontier and `interval_capacity` intervals
  // (those ending within them). kInvalidArgument when either is < 1. Allocates.
  Status allocate(int frame_capacity, int interval_capacity);
  // Forgets everything; the next frame closed is `first_frame`.
  void reset(int first_frame = 0);

  // Frames <= frontier() are closed: their intervals are all in and V is final there.
  int frontier() const { return frontier_; }
  // The floor: intervals must start at or after it (the last committed end, or forgotten frames).
  int floor() const { return floor_; }

  // Adds an interval ending at the next frame to close (frontier() + 1) or later; intervals of
  // one end frame in the order ties should break (offline: ascending first). False (and
  // nothing added) when it ends at a closed frame, starts before the floor, has first > last,
  // a weight <= 0 or non-finite, or the store is full.
  bool add(const DecodedInterval& interval);
  // Closes frames up to `frame` (their V become final). Intervals ending there must be added first.
  void close_until(int frame);

  // Commits the best set's intervals ending <= horizon (not yet committed), oldest first, into
  // `out` (up to out_capacity; the rest stay uncommitted); returns how many.
  int commit(int horizon, DecodedInterval* out, int out_capacity);
  // Closes nothing more and commits the whole best set (as commit(frontier())).
  int finish(DecodedInterval* out, int out_capacity) { return commit(frontier_, out, out_capacity); }

  long long forgotten_frames() const { return forgotten_; }  // floor moves forced by the capacity

 private:
  struct Frame {
    double value = 0.0;  // V(f) relative to V(floor) = 0
    long long best = -1; // position of the interval that made V(f) (-1: V(f - 1))
    long long begin = 0; // positions [begin, end) of the intervals ending at f
    long long end = 0;
  };
  Frame& frame(int f) { return frames_[static_cast<std::size_t>(f % frame_capacity_)]; }
  const Frame& frame(int f) const { return frames_[static_cast<std::size_t>(f % frame_capacity_)]; }
  DecodedInterval& stored(long long p) { return intervals_[static_cast<std::size_t>(p % interval_capacity_)]; }
  const DecodedInterval& stored(long long p) const {
    return intervals_[static_cast<std::size_t>(p % interval_capacity_)];
  }
  double value_at(int f) const { return f <= floor_ ? 0.0 : frame(f).value; }
  void solve_frame(int f);
  void raise_floor(int new_floor);
  int traceback() const;  // the best set into trace_, newest first; returns how many

  int frame_capacity_ = 0, interval_capacity_ = 0;
  std::vector<Frame> frames_;
  std::vector<DecodedInterval> intervals_;
  mutable std::vector<long long> trace_;  // traceback scratch (frame_capacity)
  int frontier_ = -1, floor_ = 0;
  long long first_position_ = 0, next_position_ = 0, end_position_ = 0;  // stored [first, end); next: not yet in a closed frame
  long long forgotten_ = 0;
};

}  // namespace labanseg
