#include "labanseg/runtime/segment_band.h"

namespace labanseg {

long long SegmentBand::candidate_count() const {
  long long n = 0;
  for (int length = min_length_; length <= max_length_; ++length) {
    if (frames_ >= length) n += frames_ - length + 1;
  }
  return n;
}

}  // namespace labanseg
