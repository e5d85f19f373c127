// Private to the runtime: O(1) range max/min over many per-frame signals at once.
//
// Block decomposition (block = 16 frames): per frame the running max/min since its block's
// start (prefix) and until its block's end (suffix), and a sparse table over block extrema.
// A query [lo, hi] that spans blocks is max(suffix[lo], prefix[hi], sparse(inner blocks)); one
// inside a block scans at most 16 frames. Memory is about 5 doubles per frame and channel
// (against log2(frames) for a plain sparse table), so long takes stay affordable. Values are
// kept in double so that an extremum minus a start value (a displacement) is exact.
//
// Every array is frame-major (all channels of one frame together) so that evaluating every
// channel for one window reads a few contiguous rows.
#pragma once

#include <algorithm>
#include <cstddef>

namespace labanseg::feature_bank_detail {

struct ExtremaLayout {
  static constexpr int kBlock = 16;
  int frames = 0;
  int channels = 0;
  int blocks = 0;
  int levels = 0;  // sparse-table levels over blocks (>= 1)

  std::size_t plane() const { return static_cast<std::size_t>(frames) * channels; }
  std::size_t block_plane() const {
    return static_cast<std::size_t>(levels) * static_cast<std::size_t>(blocks) * channels;
  }
  // Offsets (in elements) of each array in the storage.
  std::size_t values_at() const { return 0; }
  std::size_t prefix_max_at() const { return plane(); }
  std::size_t suffix_max_at() const { return 2 * plane(); }
  std::size_t prefix_min_at() const { return 3 * plane(); }
  std::size_t suffix_min_at() const { return 4 * plane(); }
  std::size_t block_max_at() const { return 5 * plane(); }
  std::size_t block_min_at() const { return 5 * plane() + block_plane(); }
  std::size_t size() const { return 5 * plane() + 2 * block_plane(); }
};

ExtremaLayout extrema_layout(int frames, int channels);

// Fills `storage` (layout.size() doubles) from `values` (frames x channels).
void build_extrema(const ExtremaLayout& layout, const double* values, double* storage);

// The stored value of `channel` at `frame`.
inline double stored_value(const ExtremaLayout& layout, const double* storage, int frame,
                           int channel) {
  return storage[layout.values_at() + static_cast<std::size_t>(frame) * layout.channels + channel];
}

// Max and min of `channel` over frames [lo, hi], 0 <= lo <= hi < frames.
void channel_extrema(const ExtremaLayout& layout, const double* storage, int channel, int lo,
                     int hi, double& max_out, double& min_out);

// A window [lo, hi] decomposed once for many channels (channel_extrema does the same per call).
struct WindowQuery {
  int lo = 0, hi = 0;
  bool inside = true;  // within one block: scan the values
  int level = -1;      // sparse-table level of the inner blocks, -1 when there are none
  int b1 = 0, b2 = 0;  // the two inner-block entries of that level
};
WindowQuery window_query(int lo, int hi);

// Max (kMax) or min (kMin) of `channel` over the window: the value query_extrema() gives.
template <bool kMax>
inline double query_extremum(const ExtremaLayout& l, const double* storage, const WindowQuery& q,
                             int channel) {
  const std::size_t n = static_cast<std::size_t>(l.channels);
  const auto pick = [](double a, double b) { return kMax ? (a < b ? b : a) : (b < a ? b : a); };
  if (q.inside) {
    const double* v = storage + l.values_at() + static_cast<std::size_t>(q.lo) * n + channel;
    double r = *v;
    for (int f = q.lo + 1; f <= q.hi; ++f) {
      v += n;
      r = kMax ? (*v > r ? *v : r) : (*v < r ? *v : r);
    }
    return r;
  }
  const std::size_t at_lo = static_cast<std::size_t>(q.lo) * n + channel;
  const std::size_t at_hi = static_cast<std::size_t>(q.hi) * n + channel;
  double r = kMax ? pick(storage[l.suffix_max_at() + at_lo], storage[l.prefix_max_at() + at_hi])
                  : pick(storage[l.suffix_min_at() + at_lo], storage[l.prefix_min_at() + at_hi]);
  if (q.level >= 0) {
    const std::size_t row = static_cast<std::size_t>(q.level) * l.blocks;
    const std::size_t e1 = (row + q.b1) * n + channel, e2 = (row + q.b2) * n + channel;
    const std::size_t at = kMax ? l.block_max_at() : l.block_min_at();
    r = pick(r, pick(storage[at + e1], storage[at + e2]));
  }
  return r;
}

// Max and min of `channel` over the window: the same values as channel_extrema(lo, hi).
inline void query_extrema(const ExtremaLayout& l, const double* storage, const WindowQuery& q,
                          int channel, double& max_out, double& min_out) {
  const std::size_t n = static_cast<std::size_t>(l.channels);
  if (q.inside) {
    const double* v = storage + l.values_at() + static_cast<std::size_t>(q.lo) * n + channel;
    double mx = *v, mn = mx;
    for (int f = q.lo + 1; f <= q.hi; ++f) {
      v += n;
      const double x = *v;
      mx = x > mx ? x : mx;
      mn = x < mn ? x : mn;
    }
    max_out = mx;
    min_out = mn;
    return;
  }
  const std::size_t at_lo = static_cast<std::size_t>(q.lo) * n + channel;
  const std::size_t at_hi = static_cast<std::size_t>(q.hi) * n + channel;
  double mx = std::max(storage[l.suffix_max_at() + at_lo], storage[l.prefix_max_at() + at_hi]);
  double mn = std::min(storage[l.suffix_min_at() + at_lo], storage[l.prefix_min_at() + at_hi]);
  if (q.level >= 0) {
    const std::size_t row = static_cast<std::size_t>(q.level) * l.blocks;
    const std::size_t e1 = (row + q.b1) * n + channel, e2 = (row + q.b2) * n + channel;
    mx = std::max(mx, std::max(storage[l.block_max_at() + e1], storage[l.block_max_at() + e2]));
    mn = std::min(mn, std::min(storage[l.block_min_at() + e1], storage[l.block_min_at() + e2]));
  }
  max_out = mx;
  min_out = mn;
}

// Max and min of every channel over frames [lo, hi] into max_out/min_out (channels each).
void all_extrema(const ExtremaLayout& layout, const double* storage, int lo, int hi,
                 double* max_out, double* min_out);

}  // namespace labanseg::feature_bank_detail
