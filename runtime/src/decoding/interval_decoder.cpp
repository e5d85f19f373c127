#include "labanseg/runtime/interval_decoder.h"

#include <algorithm>
#include <cmath>

namespace labanseg {

Status IntervalDecoder::allocate(int frame_capacity, int interval_capacity) {
  if (frame_capacity < 1 || interval_capacity < 1) return Status::kInvalidArgument;
  frame_capacity_ = frame_capacity;
  interval_capacity_ = interval_capacity;
  frames_.assign(static_cast<std::size_t>(frame_capacity), Frame{});
  intervals_.assign(static_cast<std::size_t>(interval_capacity), DecodedInterval{});
  trace_.assign(static_cast<std::size_t>(frame_capacity) + 1, 0);
  reset();
  return Status::kOk;
}

void IntervalDecoder::reset(int first_frame) {
  frontier_ = first_frame - 1;
  floor_ = first_frame;
  first_position_ = next_position_ = end_position_ = 0;
  forgotten_ = 0;
}

bool IntervalDecoder::add(const DecodedInterval& interval) {
  if (frame_capacity_ == 0 || interval.last <= frontier_ || interval.first < floor_ || interval.first > interval.last ||
      !std::isfinite(interval.weight) || !(interval.weight > 0.0)) {
    return false;
  }
  if (end_position_ > first_position_ && stored(end_position_ - 1).last > interval.last) return false;
  if (end_position_ - first_position_ == interval_capacity_) return false;
  stored(end_position_++) = interval;
  return true;
}

// V(f) from V(f - 1) and the intervals ending at f that start at or after the floor.
void IntervalDecoder::solve_frame(int f) {
  Frame& fr = frame(f);
  fr.value = value_at(f - 1);
  fr.best = -1;
  for (long long p = std::max(fr.begin, first_position_); p < fr.end; ++p) {
    const DecodedInterval& iv = stored(p);
    if (iv.first < floor_) continue;
    const double with = value_at(iv.first) + iv.weight;
    if (with > fr.value) {
      fr.value = with;
      fr.best = p;
    }
  }
}

void IntervalDecoder::close_until(int last_frame) {
  if (frame_capacity_ == 0) return;
  for (int f = frontier_ + 1; f <= last_frame; ++f) {
    // The ring holds frames (f - capacity, f]: when it is full, forget its oldest eighth.
    if (f - floor_ >= frame_capacity_) {
      forgotten_ += 1;
      raise_floor(f - frame_capacity_ + std::max(1, frame_capacity_ / 8));
    }
    Frame& fr = frame(f);
    fr.begin = next_position_;
    while (next_position_ < end_position_ && stored(next_position_).last == f) ++next_position_;
    fr.end = next_position_;
    frontier_ = f;
    solve_frame(f);
  }
}

// New floor: frames at or below it are the baseline (V = 0); the frames above it are solved
// again without the intervals that start below it; intervals ending at or below it are dropped.
void IntervalDecoder::raise_floor(int new_floor) {
  if (new_floor <= floor_) return;
  floor_ = new_floor;
  while (first_position_ < next_position_ && stored(first_position_).last <= floor_) ++first_position_;
  for (int f = floor_ + 1; f <= frontier_; ++f) solve_frame(f);
}

int IntervalDecoder::traceback() const {
  int n = 0;
  for (int f = frontier_; f > floor_;) {
    const Frame& fr = frame(f);
    if (fr.best >= 0) {
      trace_[static_cast<std::size_t>(n++)] = fr.best;
      f = stored(fr.best).first;
    } else {
      --f;
    }
  }
  return n;
}

int IntervalDecoder::commit(int horizon, DecodedInterval* out, int out_capacity) {
  const int n = traceback();
  int written = 0;
  for (int k = n - 1; k >= 0 && written < out_capacity; --k) {
    const DecodedInterval& iv = stored(trace_[static_cast<std::size_t>(k)]);
    if (iv.last > horizon) break;
    out[written++] = iv;
  }
  if (written > 0) raise_floor(out[written - 1].last);
  return written;
}

}  // namespace labanseg
