#include "labanseg/authoring/picture/score_chart.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <stb/stb_image_write.h>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

namespace {

// [SECTION] A 5x7 bitmap font: each glyph is 7 rows of 5 bits, most significant bit left.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};

constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
    {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
    {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
    {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
    {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}},
    {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}},
    {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}},
    {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
};

const Glyph* glyph(char c) {
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont) {
    if (g.c == lower) return &g;
  }
  return nullptr;
}

// [SECTION] A small RGB canvas.
struct Rgb {
  std::uint8_t r, g, b;
};

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), pixels_(static_cast<std::size_t>(w * h * 3), 255) {}
  int width() const { return w_; }
  int height() const { return h_; }
  const std::uint8_t* data() const { return pixels_.data(); }

  void fill_rect(int x0, int y0, int x1, int y1, Rgb c) {  // inclusive corners, any order
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    for (int y = std::max(0, y0); y <= std::min(h_ - 1, y1); ++y) {
      for (int x = std::max(0, x0); x <= std::min(w_ - 1, x1); ++x) {
        std::uint8_t* p = &pixels_[static_cast<std::size_t>((y * w_ + x) * 3)];
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }
    }
  }
  // Text with its top-left corner at (x, y); each font pixel is scale x scale.
  void text(int x, int y, const std::string& s, int scale, Rgb c) {
    for (char ch : s) {
      if (const Glyph* g = glyph(ch)) {
        for (int row = 0; row < 7; ++row) {
          for (int col = 0; col < 5; ++col) {
            if (g->rows[row] & (0x10 >> col)) {
              fill_rect(x + col * scale, y + row * scale, x + (col + 1) * scale - 1,
                        y + (row + 1) * scale - 1, c);
            }
          }
        }
      }
      x += 6 * scale;
    }
  }
  static int text_width(const std::string& s, int scale) {
    return static_cast<int>(s.size()) * 6 * scale - scale;
  }

 private:
  int w_, h_;
  std::vector<std::uint8_t> pixels_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::fabs(v - std::round(v)) < 1e-9 ? "%.0f" : "%.1f", v);
  return buf;
}

// A "nice" grid step (1, 2 or 5 times a power of ten) giving about four lines over `range`.
double nice_step(double range) {
  const double raw = range / 4.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

void write_score_chart_png(const std::string& path, const std::string& title,
                           const std::vector<ScoreBar>& bars) {
  if (bars.size() > 64) throw InputError::in_file(path, "a score chart holds at most 64 bars");
  const int bar_w = 70, gap = 50, left = 80, right = 30, top = 70, plot_h = 300, bottom = 60;
  const int n = static_cast<int>(bars.size());
  const int width = std::max(360, left + right + n * (bar_w + gap));
  const int height = top + plot_h + bottom;
  Canvas canvas(width, height);

  double lo = 0.0, hi = 0.0;
  for (const ScoreBar& b : bars) {
    if (std::isfinite(b.value)) {
      lo = std::min(lo, b.value);
      hi = std::max(hi, b.value);
    }
  }
  if (hi - lo < 1e-9) hi = lo + 1.0;
  const double step = nice_step(hi - lo);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  auto y_of = [&](double v) {
    return top + static_cast<int>(std::lround((hi - v) / (hi - lo) * plot_h));
  };

  const Rgb ink{40, 40, 40}, grid{220, 220, 220}, pos{70, 110, 180}, neg{200, 90, 80};
  canvas.text(left, 20, title, 2, ink);
  for (double v = lo; v <= hi + step * 0.5; v += step) {
    const int y = y_of(v);
    canvas.fill_rect(left, y, width - right, y, grid);
    const std::string label = number(v);
    canvas.text(left - 10 - Canvas::text_width(label, 2), y - 7, label, 2, ink);
  }
  const int zero = y_of(0.0);
  canvas.fill_rect(left, zero, width - right, zero + 1, ink);
  for (int k = 0; k < n; ++k) {
    const ScoreBar& b = bars[static_cast<std::size_t>(k)];
    const int x0 = left + gap / 2 + k * (bar_w + gap);
    const double v = std::isfinite(b.value) ? b.value : 0.0;
    const int y = y_of(v);
    canvas.fill_rect(x0, zero, x0 + bar_w - 1, y, v >= 0.0 ? pos : neg);
    const std::string value = number(v);
    const int value_y = v >= 0.0 ? y - 20 : y + 6;
    canvas.text(x0 + (bar_w - Canvas::text_width(value, 2)) / 2, value_y, value, 2, ink);
    const int label_w = Canvas::text_width(b.label, 2);
    canvas.text(x0 + (bar_w - label_w) / 2, top + plot_h + 20, b.label, 2, ink);
  }
  if (stbi_write_png(path.c_str(), canvas.width(), canvas.height(), 3, canvas.data(),
                     canvas.width() * 3) == 0) {
    throw InputError::in_file(path, "cannot write the chart PNG (folder missing or not writable?)");
  }
}

}  // namespace labanseg
