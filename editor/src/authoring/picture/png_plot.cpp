// [SECTION] Font   — the classic 5x7 glyphs, one byte per column, bit 0 at the top
// [SECTION] Canvas — pixels, lines, text, PNG
// [SECTION] Axes   — ticks and labels
// [SECTION] Plots  — line plots, heatmaps
#include "labanseg/authoring/picture/png_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <stb/stb_image_write.h>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg {
namespace {

// [SECTION] Font: ASCII 32..126.
constexpr std::uint8_t kFont5x7[95][5] = {
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5f, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},
    {0x14, 0x7f, 0x14, 0x7f, 0x14}, {0x24, 0x2a, 0x7f, 0x2a, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},
    {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1c, 0x22, 0x41, 0x00},
    {0x00, 0x41, 0x22, 0x1c, 0x00}, {0x14, 0x08, 0x3e, 0x08, 0x14}, {0x08, 0x08, 0x3e, 0x08, 0x08},
    {0x00, 0x50, 0x30, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00},
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3e, 0x51, 0x49, 0x45, 0x3e}, {0x00, 0x42, 0x7f, 0x40, 0x00},
    {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4b, 0x31}, {0x18, 0x14, 0x12, 0x7f, 0x10},
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3c, 0x4a, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03},
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1e}, {0x00, 0x36, 0x36, 0x00, 0x00},
    {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14},
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3e},
    {0x7e, 0x11, 0x11, 0x11, 0x7e}, {0x7f, 0x49, 0x49, 0x49, 0x36}, {0x3e, 0x41, 0x41, 0x41, 0x22},
    {0x7f, 0x41, 0x41, 0x22, 0x1c}, {0x7f, 0x49, 0x49, 0x49, 0x41}, {0x7f, 0x09, 0x09, 0x09, 0x01},
    {0x3e, 0x41, 0x49, 0x49, 0x7a}, {0x7f, 0x08, 0x08, 0x08, 0x7f}, {0x00, 0x41, 0x7f, 0x41, 0x00},
    {0x20, 0x40, 0x41, 0x3f, 0x01}, {0x7f, 0x08, 0x14, 0x22, 0x41}, {0x7f, 0x40, 0x40, 0x40, 0x40},
    {0x7f, 0x02, 0x0c, 0x02, 0x7f}, {0x7f, 0x04, 0x08, 0x10, 0x7f}, {0x3e, 0x41, 0x41, 0x41, 0x3e},
    {0x7f, 0x09, 0x09, 0x09, 0x06}, {0x3e, 0x41, 0x51, 0x21, 0x5e}, {0x7f, 0x09, 0x19, 0x29, 0x46},
    {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7f, 0x01, 0x01}, {0x3f, 0x40, 0x40, 0x40, 0x3f},
    {0x1f, 0x20, 0x40, 0x20, 0x1f}, {0x3f, 0x40, 0x38, 0x40, 0x3f}, {0x63, 0x14, 0x08, 0x14, 0x63},
    {0x07, 0x08, 0x70, 0x08, 0x07}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7f, 0x41, 0x41, 0x00},
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7f, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04},
    {0x40, 0x40, 0x40, 0x40, 0x40}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78},
    {0x7f, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7f},
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7e, 0x09, 0x01, 0x02}, {0x0c, 0x52, 0x52, 0x52, 0x3e},
    {0x7f, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7d, 0x40, 0x00}, {0x20, 0x40, 0x44, 0x3d, 0x00},
    {0x7f, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7f, 0x40, 0x00}, {0x7c, 0x04, 0x18, 0x04, 0x78},
    {0x7c, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0x7c, 0x14, 0x14, 0x14, 0x08},
    {0x08, 0x14, 0x14, 0x18, 0x7c}, {0x7c, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x20},
    {0x04, 0x3f, 0x44, 0x40, 0x20}, {0x3c, 0x40, 0x40, 0x20, 0x7c}, {0x1c, 0x20, 0x40, 0x20, 0x1c},
    {0x3c, 0x40, 0x30, 0x40, 0x3c}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x0c, 0x50, 0x50, 0x50, 0x3c},
    {0x44, 0x64, 0x54, 0x4c, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7f, 0x00, 0x00},
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x10, 0x08, 0x08, 0x10, 0x08},
};

const std::uint8_t* glyph(char ch) {
  const int c = static_cast<unsigned char>(ch);
  return kFont5x7[(c >= 32 && c <= 126) ? c - 32 : '?' - 32];
}

Rgb mix(Rgb a, Rgb b, double t) {
  auto m = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * t));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

// Maps data values to pixels along one axis (optionally logarithmic).
struct AxisMap {
  double lo = 0, hi = 1;
  int p0 = 0, p1 = 1;  // pixel of lo and of hi
  bool log = false;
  double t(double v) const {
    if (log) return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    return (v - lo) / (hi - lo);
  }
  double px(double v) const { return p0 + (p1 - p0) * t(v); }
};

void data_range(const std::vector<PlotSeries>& series, bool x_axis, bool log, double& lo,
                double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const PlotSeries& s : series) {
    for (double v : x_axis ? s.x : s.y) {
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) {
    lo = log ? 1 : 0;
    hi = log ? 10 : 1;
  }
  if (hi <= lo) {
    const double pad = log ? lo : (lo == 0 ? 1 : std::fabs(lo) * 0.1);
    hi = lo + pad;
    if (!log) lo -= pad;
  }
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  for (double d = std::pow(10.0, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10) {
    if (d >= lo * 0.9999) t.push_back(d);
  }
  return t;
}

}  // namespace

// [SECTION] Canvas

Rgb plot_palette(int i) {
  static const Rgb kColors[] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44},   {255, 127, 14},
                                {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}};
  return kColors[((i % 8) + 8) % 8];
}

Rgb colormap_viridis(double t) {
  static const Rgb kStops[] = {{68, 1, 84},    {72, 40, 120},  {62, 74, 137},  {49, 104, 142},
                               {38, 130, 142}, {31, 158, 137}, {53, 183, 121}, {109, 205, 89},
                               {180, 222, 44}, {253, 231, 37}};
  if (!std::isfinite(t)) return kGrey;
  t = std::clamp(t, 0.0, 1.0) * 9.0;
  const int i = std::min(8, static_cast<int>(t));
  return mix(kStops[i], kStops[i + 1], t - i);
}

Canvas::Canvas(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw std::invalid_argument("Canvas: size out of range");
  }
  pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < pixels_.size(); i += 3) {
    pixels_[i] = background.r;
    pixels_[i + 1] = background.g;
    pixels_[i + 2] = background.b;
  }
}

Rgb Canvas::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  pixels_[i] = c.r;
  pixels_[i + 1] = c.g;
  pixels_[i + 2] = c.b;
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1);
  y1 = std::min(y1, height_ - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) set(x, y, c);
  }
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c) {
  line(x0, y0, x1, y0, c);
  line(x1, y0, x1, y1, c);
  line(x1, y1, x0, y1, c);
  line(x0, y1, x0, y0, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clamp far-away ends so a wild value cannot make the loop huge.
  const double lim = 4.0 * std::max(width_, height_);
  x0 = std::clamp(x0, -lim, lim);
  x1 = std::clamp(x1, -lim, lim);
  y0 = std::clamp(y0, -lim, lim);
  y1 = std::clamp(y1, -lim, lim);
  const int steps =
      static_cast<int>(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))) + 1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    const double t = steps > 0 ? static_cast<double>(i) / steps : 0.0;
    const int x = static_cast<int>(std::lround(x0 + (x1 - x0) * t));
    const int y = static_cast<int>(std::lround(y0 + (y1 - y0) * t));
    for (int dy = lo; dy <= hi; ++dy) {
      for (int dx = lo; dx <= hi; ++dx) set(x + dx, y + dy, c);
    }
  }
}

void Canvas::dashed_line(double x0, double y0, double x1, double y1, Rgb c, int dash) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (!(length > 0) || dash < 1) return;
  for (double s = 0; s < length; s += 2.0 * dash) {
    const double e = std::min(length, s + dash);
    line(x0 + (x1 - x0) * s / length, y0 + (y1 - y0) * s / length, x0 + (x1 - x0) * e / length,
         y0 + (y1 - y0) * e / length, c);
  }
}

int Canvas::text_width(const std::string& s, int scale) {
  return s.empty() ? 0 : (static_cast<int>(s.size()) * 6 - 1) * scale;
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale, TextAlign align,
                  bool vertical) {
  const int w = text_width(s, scale);
  const int shift = align == TextAlign::kCentre ? w / 2 : (align == TextAlign::kRight ? w : 0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::uint8_t* g = glyph(s[k]);
    for (int col = 0; col < 5; ++col) {
      for (int row = 0; row < 7; ++row) {
        if (!(g[col] >> row & 1)) continue;
        const int u = static_cast<int>(k) * 6 * scale + col * scale;  // along the text
        const int v = row * scale;                                    // across it
        for (int a = 0; a < scale; ++a) {
          for (int b = 0; b < scale; ++b) {
            if (vertical) {
              set(x + v + b, y + shift - (u + a), c);
            } else {
              set(x - shift + u + a, y + v + b, c);
            }
          }
        }
      }
    }
  }
}

void Canvas::write_png(const std::string& path) const {
  // Encoded in memory, then written atomically: a reader (or a killed batch) never sees half a PNG.
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &png, width_, height_, 3, pixels_.data(), width_ * 3)) {
    throw InputError::in_file(path, "cannot encode the PNG");
  }
  write_file_atomically(path, png);
}

// [SECTION] Axes

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3)) {
    std::snprintf(buf, sizeof(buf), "%.0e", v);
  } else {
    const int decimals =
        step >= 1 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  }
  return buf;
}

// [SECTION] Plots

Canvas render_line_plot(const LinePlotSpec& spec) {
  Canvas c(spec.width, spec.height);
  const int left = 78, right = spec.width - 24, top = spec.title.empty() ? 20 : 44;
  const int bottom = spec.height - 56;
  AxisMap xa, ya;
  xa.log = spec.log_x;
  ya.log = spec.log_y;
  if (spec.x_min < spec.x_max) {
    xa.lo = spec.x_min;
    xa.hi = spec.x_max;
  } else {
    data_range(spec.series, true, xa.log, xa.lo, xa.hi);
  }
  if (spec.y_min < spec.y_max) {
    ya.lo = spec.y_min;
    ya.hi = spec.y_max;
  } else {
    data_range(spec.series, false, ya.log, ya.lo, ya.hi);
    if (!ya.log) {
      const double pad = 0.05 * (ya.hi - ya.lo);
      ya.lo -= pad;
      ya.hi += pad;
    }
  }
  xa.p0 = left;
  xa.p1 = right;
  ya.p0 = bottom;
  ya.p1 = top;

  // Grid and ticks.
  const std::vector<double> xt = xa.log ? log_ticks(xa.lo, xa.hi) : nice_ticks(xa.lo, xa.hi, 8);
  const std::vector<double> yt = ya.log ? log_ticks(ya.lo, ya.hi) : nice_ticks(ya.lo, ya.hi, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : xt) {
    const double px = xa.px(v);
    c.line(px, top, px, bottom, kLightGrey);
    c.line(px, bottom, px, bottom + 5, kBlack);
    c.text(static_cast<int>(std::lround(px)), bottom + 9, tick_label(v, xa.log ? v : xstep), kBlack,
           1, TextAlign::kCentre);
  }
  for (double v : yt) {
    const double py = ya.px(v);
    c.line(left, py, right, py, kLightGrey);
    c.line(left - 5, py, left, py, kBlack);
    c.text(left - 8, static_cast<int>(std::lround(py)) - 4, tick_label(v, ya.log ? v : ystep),
           kBlack, 1, TextAlign::kRight);
  }
  // Markers, then the series, clipped to the plot area by skipping segments outside it.
  for (const PlotMarker& m : spec.markers) {
    if (!(m.x >= xa.lo && m.x <= xa.hi)) continue;
    const double px = xa.px(m.x);
    c.dashed_line(px, top, px, bottom, m.color);
    if (!m.label.empty()) c.text(static_cast<int>(px) + 4, top + 4, m.label, m.color);
  }
  auto inside = [&](double px, double py) {
    return px >= left - 1 && px <= right + 1 && py >= top - 1 && py <= bottom + 1;
  };
  for (const PlotSeries& s : spec.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if ((xa.log && s.x[i] <= 0) || (ya.log && s.y[i] <= 0)) continue;
      const double px = xa.px(s.x[i]), py = ya.px(s.y[i]);
      if (i > 0 && !(xa.log && s.x[i - 1] <= 0) && !(ya.log && s.y[i - 1] <= 0)) {
        const double qx = xa.px(s.x[i - 1]), qy = ya.px(s.y[i - 1]);
        if (inside(px, py) && inside(qx, qy)) c.line(qx, qy, px, py, s.color, s.thickness);
      }
      if (s.markers && inside(px, py)) {
        c.fill_rect(static_cast<int>(px) - 2, static_cast<int>(py) - 2, static_cast<int>(px) + 2,
                    static_cast<int>(py) + 2, s.color);
      }
    }
  }
  c.rect(left, top, right, bottom, kBlack);
  if (!spec.title.empty()) c.text(spec.width / 2, 12, spec.title, kBlack, 2, TextAlign::kCentre);
  if (!spec.x_label.empty())
    c.text((left + right) / 2, spec.height - 22, spec.x_label, kBlack, 1, TextAlign::kCentre);
  if (!spec.y_label.empty())
    c.text(14, (top + bottom) / 2, spec.y_label, kBlack, 1, TextAlign::kCentre, true);
  // Legend.
  int labelled = 0, widest = 0;
  for (const PlotSeries& s : spec.series) {
    if (s.label.empty()) continue;
    ++labelled;
    widest = std::max(widest, Canvas::text_width(s.label));
  }
  if (labelled > 0) {
    const int lw = widest + 40, lh = labelled * 14 + 8;
    const int lx = right - lw - 8, ly = top + 8;
    c.fill_rect(lx, ly, lx + lw, ly + lh, kWhite);
    c.rect(lx, ly, lx + lw, ly + lh, kGrey);
    int row = 0;
    for (const PlotSeries& s : spec.series) {
      if (s.label.empty()) continue;
      const int y = ly + 8 + row * 14;
      c.line(lx + 6, y + 3, lx + 26, y + 3, s.color, s.thickness);
      c.text(lx + 32, y, s.label, kBlack);
      ++row;
    }
  }
  return c;
}

Canvas render_heatmap(const HeatmapSpec& spec) {
  if (spec.rows < 1 || spec.cols < 1 ||
      spec.values.size() !=
          static_cast<std::size_t>(spec.rows) * static_cast<std::size_t>(spec.cols)) {
    throw std::invalid_argument("render_heatmap: values must hold rows x cols cells");
  }
  Canvas c(spec.width, spec.height);
  const int left = 78, right = spec.width - 110, top = spec.title.empty() ? 20 : 44;
  const int bottom = spec.height - 56;
  double vlo = spec.v_min, vhi = spec.v_max;
  if (!(vlo < vhi)) {
    vlo = INFINITY;
    vhi = -INFINITY;
    for (double v : spec.values) {
      if (!std::isfinite(v)) continue;
      vlo = std::min(vlo, v);
      vhi = std::max(vhi, v);
    }
    if (!std::isfinite(vlo)) vlo = 0, vhi = 1;
    if (!(vhi > vlo)) vhi = vlo + 1;
  }
  const int pw = right - left, ph = bottom - top;
  for (int py = 0; py <= ph; ++py) {
    const int row_from_top = std::min(spec.rows - 1, py * spec.rows / (ph + 1));
    const int row = spec.y_down ? row_from_top : spec.rows - 1 - row_from_top;
    for (int px = 0; px <= pw; ++px) {
      const int col = std::min(spec.cols - 1, px * spec.cols / (pw + 1));
      const double v =
          spec.values[static_cast<std::size_t>(row) * static_cast<std::size_t>(spec.cols) +
                      static_cast<std::size_t>(col)];
      c.set(left + px, top + py,
            std::isfinite(v) ? colormap_viridis((v - vlo) / (vhi - vlo)) : kLightGrey);
    }
  }
  AxisMap xa{spec.x_min, spec.x_max, left, right, false};
  AxisMap ya{spec.y_min, spec.y_max, spec.y_down ? top : bottom, spec.y_down ? bottom : top, false};
  const std::vector<double> xt = nice_ticks(std::min(xa.lo, xa.hi), std::max(xa.lo, xa.hi), 8);
  const std::vector<double> yt = nice_ticks(std::min(ya.lo, ya.hi), std::max(ya.lo, ya.hi), 8);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0,
               ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : xt) {
    const double px = xa.px(v);
    c.line(px, bottom, px, bottom + 5, kBlack);
    c.text(static_cast<int>(std::lround(px)), bottom + 9, tick_label(v, xstep), kBlack, 1,
           TextAlign::kCentre);
  }
  for (double v : yt) {
    const double py = ya.px(v);
    c.line(left - 5, py, left, py, kBlack);
    c.text(left - 8, static_cast<int>(std::lround(py)) - 4, tick_label(v, ystep), kBlack, 1,
           TextAlign::kRight);
  }
  c.rect(left, top, right, bottom, kBlack);
  // Colour bar.
  const int bx0 = right + 24, bx1 = right + 44;
  for (int py = top; py <= bottom; ++py) {
    const double t = 1.0 - static_cast<double>(py - top) / std::max(1, bottom - top);
    c.line(bx0, py, bx1, py, colormap_viridis(t));
  }
  c.rect(bx0, top, bx1, bottom, kBlack);
  const std::vector<double> vt = nice_ticks(vlo, vhi, 6);
  const double vstep = vt.size() > 1 ? vt[1] - vt[0] : 1.0;
  for (double v : vt) {
    const double py = bottom - (bottom - top) * (v - vlo) / (vhi - vlo);
    c.line(bx1, py, bx1 + 4, py, kBlack);
    c.text(bx1 + 7, static_cast<int>(std::lround(py)) - 4, tick_label(v, vstep), kBlack);
  }
  if (!spec.value_label.empty())
    c.text(spec.width - 10, (top + bottom) / 2, spec.value_label, kBlack, 1, TextAlign::kCentre,
           true);
  if (!spec.title.empty()) c.text(spec.width / 2, 12, spec.title, kBlack, 2, TextAlign::kCentre);
  if (!spec.x_label.empty())
    c.text((left + right) / 2, spec.height - 22, spec.x_label, kBlack, 1, TextAlign::kCentre);
  if (!spec.y_label.empty())
    c.text(14, (top + bottom) / 2, spec.y_label, kBlack, 1, TextAlign::kCentre, true);
  return c;
}

}  // namespace labanseg
