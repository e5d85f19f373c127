// Block range-extremum tables (feature_bank_extrema.h).
#include "feature_bank_extrema.h"

#include <algorithm>

namespace labanseg::feature_bank_detail {
namespace {

constexpr int B = ExtremaLayout::kBlock;

int floor_log2(int x) {  // x >= 1
  int k = 0;
  while ((x >> (k + 1)) != 0) ++k;
  return k;
}

std::size_t at(const ExtremaLayout& l, int frame, int channel) {
  return static_cast<std::size_t>(frame) * l.channels + channel;
}
std::size_t block_at(const ExtremaLayout& l, int level, int block, int channel) {
  return (static_cast<std::size_t>(level) * l.blocks + block) * l.channels + channel;
}

}  // namespace

ExtremaLayout extrema_layout(int frames, int channels) {
  ExtremaLayout l;
  l.frames = frames;
  l.channels = channels;
  l.blocks = (frames + B - 1) / B;
  l.levels = l.blocks > 0 ? floor_log2(l.blocks) + 1 : 0;
  return l;
}

void build_extrema(const ExtremaLayout& l, const double* values, double* storage) {
  double* v = storage + l.values_at();
  double* pmax = storage + l.prefix_max_at();
  double* smax = storage + l.suffix_max_at();
  double* pmin = storage + l.prefix_min_at();
  double* smin = storage + l.suffix_min_at();
  double* bmax = storage + l.block_max_at();
  double* bmin = storage + l.block_min_at();
  const int c_count = l.channels;
  for (int f = 0; f < l.frames; ++f) {
    for (int c = 0; c < c_count; ++c) {
      v[at(l, f, c)] = values[at(l, f, c)];
    }
  }
  for (int b = 0; b < l.blocks; ++b) {
    const int lo = b * B;
    const int hi = std::min(lo + B, l.frames) - 1;
    for (int c = 0; c < c_count; ++c) {
      pmax[at(l, lo, c)] = pmin[at(l, lo, c)] = v[at(l, lo, c)];
      for (int f = lo + 1; f <= hi; ++f) {
        pmax[at(l, f, c)] = std::max(pmax[at(l, f - 1, c)], v[at(l, f, c)]);
        pmin[at(l, f, c)] = std::min(pmin[at(l, f - 1, c)], v[at(l, f, c)]);
      }
      smax[at(l, hi, c)] = smin[at(l, hi, c)] = v[at(l, hi, c)];
      for (int f = hi - 1; f >= lo; --f) {
        smax[at(l, f, c)] = std::max(smax[at(l, f + 1, c)], v[at(l, f, c)]);
        smin[at(l, f, c)] = std::min(smin[at(l, f + 1, c)], v[at(l, f, c)]);
      }
      bmax[block_at(l, 0, b, c)] = pmax[at(l, hi, c)];
      bmin[block_at(l, 0, b, c)] = pmin[at(l, hi, c)];
    }
  }
  for (int k = 1; k < l.levels; ++k) {
    const int half = 1 << (k - 1);
    for (int b = 0; b + (1 << k) <= l.blocks; ++b) {
      for (int c = 0; c < c_count; ++c) {
        bmax[block_at(l, k, b, c)] =
            std::max(bmax[block_at(l, k - 1, b, c)], bmax[block_at(l, k - 1, b + half, c)]);
        bmin[block_at(l, k, b, c)] =
            std::min(bmin[block_at(l, k - 1, b, c)], bmin[block_at(l, k - 1, b + half, c)]);
      }
    }
  }
}

WindowQuery window_query(int lo, int hi) {
  WindowQuery q;
  q.lo = lo;
  q.hi = hi;
  const int bl = lo / B, bh = hi / B;
  q.inside = bl == bh;
  if (!q.inside && bh - bl >= 2) {
    q.level = floor_log2(bh - bl - 1);
    q.b1 = bl + 1;
    q.b2 = bh - (1 << q.level);
  }
  return q;
}

void channel_extrema(const ExtremaLayout& l, const double* storage, int channel, int lo, int hi,
                     double& max_out, double& min_out) {
  const int bl = lo / B;
  const int bh = hi / B;
  if (bl == bh) {
    const double* v = storage + l.values_at();
    double mx = v[at(l, lo, channel)];
    double mn = mx;
    for (int f = lo + 1; f <= hi; ++f) {
      const double x = v[at(l, f, channel)];
      mx = x > mx ? x : mx;
      mn = x < mn ? x : mn;
    }
    max_out = mx;
    min_out = mn;
    return;
  }
  double mx = std::max(storage[l.suffix_max_at() + at(l, lo, channel)],
                       storage[l.prefix_max_at() + at(l, hi, channel)]);
  double mn = std::min(storage[l.suffix_min_at() + at(l, lo, channel)],
                       storage[l.prefix_min_at() + at(l, hi, channel)]);
  if (bh - bl >= 2) {
    const int k = floor_log2(bh - bl - 1);
    const int b2 = bh - (1 << k);
    mx = std::max(mx, std::max(storage[l.block_max_at() + block_at(l, k, bl + 1, channel)],
                               storage[l.block_max_at() + block_at(l, k, b2, channel)]));
    mn = std::min(mn, std::min(storage[l.block_min_at() + block_at(l, k, bl + 1, channel)],
                               storage[l.block_min_at() + block_at(l, k, b2, channel)]));
  }
  max_out = mx;
  min_out = mn;
}

void all_extrema(const ExtremaLayout& l, const double* storage, int lo, int hi, double* max_out,
                 double* min_out) {
  const int n = l.channels;
  const int bl = lo / B;
  const int bh = hi / B;
  if (bl == bh) {
    const double* v = storage + l.values_at();
    const double* first = v + at(l, lo, 0);
    for (int c = 0; c < n; ++c) max_out[c] = min_out[c] = first[c];
    for (int f = lo + 1; f <= hi; ++f) {
      const double* row = v + at(l, f, 0);
      for (int c = 0; c < n; ++c) {
        max_out[c] = row[c] > max_out[c] ? row[c] : max_out[c];
        min_out[c] = row[c] < min_out[c] ? row[c] : min_out[c];
      }
    }
    return;
  }
  const double* smax = storage + l.suffix_max_at() + at(l, lo, 0);
  const double* pmax = storage + l.prefix_max_at() + at(l, hi, 0);
  const double* smin = storage + l.suffix_min_at() + at(l, lo, 0);
  const double* pmin = storage + l.prefix_min_at() + at(l, hi, 0);
  for (int c = 0; c < n; ++c) {
    max_out[c] = smax[c] > pmax[c] ? smax[c] : pmax[c];
    min_out[c] = smin[c] < pmin[c] ? smin[c] : pmin[c];
  }
  if (bh - bl >= 2) {
    const int k = floor_log2(bh - bl - 1);
    const int b2 = bh - (1 << k);
    const double* bmax1 = storage + l.block_max_at() + block_at(l, k, bl + 1, 0);
    const double* bmax2 = storage + l.block_max_at() + block_at(l, k, b2, 0);
    const double* bmin1 = storage + l.block_min_at() + block_at(l, k, bl + 1, 0);
    const double* bmin2 = storage + l.block_min_at() + block_at(l, k, b2, 0);
    for (int c = 0; c < n; ++c) {
      const double a = bmax1[c] > bmax2[c] ? bmax1[c] : bmax2[c];
      const double b = bmin1[c] < bmin2[c] ? bmin1[c] : bmin2[c];
      max_out[c] = a > max_out[c] ? a : max_out[c];
      min_out[c] = b < min_out[c] ? b : min_out[c];
    }
  }
}

}  // namespace labanseg::feature_bank_detail
