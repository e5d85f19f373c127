#include "labanseg/authoring/picture/score_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/picture/png_plot.h"

namespace labanseg {

namespace {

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
  canvas.text(left, 20, title, ink, 2);
  for (double v = lo; v <= hi + step * 0.5; v += step) {
    const int y = y_of(v);
    canvas.fill_rect(left, y, width - right, y, grid);
    const std::string label = number(v);
    canvas.text(left - 10 - Canvas::text_width(label, 2), y - 7, label, ink, 2);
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
    canvas.text(x0 + (bar_w - Canvas::text_width(value, 2)) / 2, value_y, value, ink, 2);
    const int label_w = Canvas::text_width(b.label, 2);
    canvas.text(x0 + (bar_w - label_w) / 2, top + plot_h + 20, b.label, ink, 2);
  }
  canvas.write_png(path);
}

}  // namespace labanseg
