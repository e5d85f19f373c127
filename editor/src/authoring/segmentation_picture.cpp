#include "labanseg/authoring/segmentation_picture.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labanseg/authoring/input_error.h"
#include "labanseg/authoring/png_plot.h"

namespace labanseg {
namespace {

constexpr int kMargin = 56;       // left/bottom room for tick labels (px)
constexpr int kCurvePx = 90;      // height of the end-score strip / width of the start-score strip
constexpr int kGapPx = 8;
constexpr int kRowPx = 22;        // one timeline row
constexpr Rgb kOffBand{236, 236, 236};
constexpr Rgb kNotEvaluated{200, 200, 205};
constexpr Rgb kMinimum{220, 40, 40};
constexpr Rgb kTruth{40, 40, 40};

// Colour range: 2nd..98th percentile of the evaluated deviations, so a few outliers do not
// wash the picture out.
void value_range(const std::vector<float>& values, float& lo, float& hi) {
  std::vector<float> v;
  for (float x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  if (v.empty()) {
    lo = 0.f;
    hi = 1.f;
    return;
  }
  std::sort(v.begin(), v.end());
  lo = v[v.size() * 2 / 100];
  hi = v[std::min(v.size() - 1, v.size() * 98 / 100)];
  if (!(hi > lo)) hi = lo + 1e-6f;
}

struct Panel {
  int x0 = 0, y0 = 0;  // top-left of the heatmap square
  int side = 0;        // pixels
  int frames = 0;
  double px_per_frame = 1.0;
  int px(int frame) const { return static_cast<int>(std::floor(frame * px_per_frame)); }
};

void draw_time_ticks_x(Canvas& canvas, int x0, int x_span, int y, int frames, bool labels) {
  const double seconds = frames / 30.0;
  for (double t : nice_ticks(0.0, seconds, 8)) {
    const int x = x0 + static_cast<int>(std::lround(t / seconds * x_span));
    canvas.line(x, y, x, y + 4, kBlack);
    if (labels) canvas.text(x, y + 6, tick_label(t, 1.0), kBlack, 1, TextAlign::kCentre);
  }
}

void draw_heatmap(Canvas& canvas, const Panel& p, const LmaLimbAnalysis& a, float lo, float hi) {
  // Each pixel shows the lowest deviation of the segments it covers: a dark boundary line
  // must survive binning.
  const double frames_per_px = 1.0 / p.px_per_frame;
  for (int py = 0; py < p.side; ++py) {
    const int a0 = static_cast<int>(py * frames_per_px);
    const int a1 = std::max(a0, static_cast<int>((py + 1) * frames_per_px) - 1);
    for (int qx = 0; qx < p.side; ++qx) {
      const int b0 = static_cast<int>(qx * frames_per_px);
      const int b1 = std::max(b0, static_cast<int>((qx + 1) * frames_per_px) - 1);
      float best = std::numeric_limits<float>::infinity();
      bool in_band = false;
      for (int s = a0; s <= a1; ++s) {
        for (int e = b0; e <= b1; ++e) {
          if (!a.band.contains(s, e)) continue;
          in_band = true;
          const float v = a.band.at(s, e);
          if (std::isfinite(v)) best = std::min(best, v);
        }
      }
      Rgb c = kOffBand;
      if (in_band) c = std::isfinite(best) ? colormap_viridis((best - lo) / (hi - lo)) : kNotEvaluated;
      canvas.set(p.x0 + qx, p.y0 + py, c);
    }
  }
  canvas.rect(p.x0 - 1, p.y0 - 1, p.x0 + p.side, p.y0 + p.side, kGrey);
}

// A score curve along the panel: horizontal (end score above the heatmap) or vertical
// (start score to its right). Minima are red ticks across the curve strip.
void draw_curve(Canvas& canvas, const Panel& p, const std::vector<float>& score,
                const std::vector<int>& minima, bool horizontal) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float v : score) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  const int strip_x0 = horizontal ? p.x0 : p.x0 + p.side + kGapPx;
  const int strip_y0 = horizontal ? p.y0 - kGapPx - kCurvePx : p.y0;
  if (horizontal) {
    canvas.rect(strip_x0 - 1, strip_y0 - 1, strip_x0 + p.side, strip_y0 + kCurvePx, kLightGrey);
  } else {
    canvas.rect(strip_x0 - 1, strip_y0 - 1, strip_x0 + kCurvePx, strip_y0 + p.side, kLightGrey);
  }
  for (int m : minima) {
    const int along = p.px(m);
    if (horizontal) {
      canvas.line(strip_x0 + along, strip_y0, strip_x0 + along, strip_y0 + kCurvePx - 1, kMinimum);
      canvas.dashed_line(p.x0 + along, p.y0, p.x0 + along, p.y0 + p.side - 1, Rgb{255, 255, 255}, 4);
    } else {
      canvas.line(strip_x0, strip_y0 + along, strip_x0 + kCurvePx - 1, strip_y0 + along, kMinimum);
      canvas.dashed_line(p.x0, p.y0 + along, p.x0 + p.side - 1, p.y0 + along, Rgb{255, 255, 255}, 4);
    }
  }
  if (!(hi > lo)) return;
  double prev_along = -1, prev_value = 0;
  for (std::size_t f = 0; f < score.size(); ++f) {
    if (!std::isfinite(score[f])) continue;
    const double along = p.px(static_cast<int>(f));
    // Low deviation (a boundary) is drawn towards the heatmap, like a trough pointing at it.
    const double value = (score[f] - lo) / (hi - lo) * (kCurvePx - 4) + 2;
    if (prev_along >= 0) {
      if (horizontal) {
        canvas.line(strip_x0 + prev_along, strip_y0 + kCurvePx - prev_value, strip_x0 + along,
                    strip_y0 + kCurvePx - value, kBlack);
      } else {
        canvas.line(strip_x0 + prev_value, strip_y0 + prev_along, strip_x0 + value, strip_y0 + along, kBlack);
      }
    }
    prev_along = along;
    prev_value = value;
  }
}

void draw_spans(Canvas& canvas, int x0, int span_px, int frames, int y, const std::vector<Segment>& segments,
                Rgb color, const std::string& label) {
  canvas.text(x0 - 6, y + 6, label, kBlack, 1, TextAlign::kRight);
  canvas.fill_rect(x0, y + kRowPx / 2, x0 + span_px - 1, y + kRowPx / 2, kLightGrey);
  for (const Segment& s : segments) {
    const int a = x0 + static_cast<int>(static_cast<double>(s.start_frame30) / frames * span_px);
    const int b = x0 + static_cast<int>(static_cast<double>(s.end_frame30) / frames * span_px);
    // Confidence shades the bar: pale = unsure.
    const double w = 0.35 + 0.65 * std::clamp(s.confidence, 0.0, 1.0);
    const Rgb c{static_cast<std::uint8_t>(255 - (255 - color.r) * w),
                static_cast<std::uint8_t>(255 - (255 - color.g) * w),
                static_cast<std::uint8_t>(255 - (255 - color.b) * w)};
    canvas.fill_rect(a, y + 3, std::max(a + 1, b), y + kRowPx - 4, c);
    canvas.rect(a, y + 3, std::max(a + 1, b), y + kRowPx - 4, color);
  }
}

}  // namespace

void write_segmentation_png(const std::string& path, const SegmentationPicture& picture) {
  if (picture.limbs.empty()) throw InputError::in_file(path, "no limb analysis to draw");
  const int frames = picture.limbs.front()->band.frames();
  const int side = std::min(frames, std::max(120, picture.max_panel_px));
  const double px_per_frame = static_cast<double>(side) / frames;
  const int panel_w = kMargin + side + kGapPx + kCurvePx + 24;
  const int n_limbs = static_cast<int>(picture.limbs.size());
  const int rows = n_limbs + 1 + (picture.truth.empty() ? 0 : 1);
  const int width = std::max(panel_w * n_limbs + 20, 640);
  const int top = 30 + 16 + kCurvePx + kGapPx;
  const int timeline_y = top + side + 34;
  const int height = timeline_y + rows * kRowPx + 40;
  Canvas canvas(width, height);
  canvas.text(10, 8, picture.title, kBlack, 2);

  std::vector<float> all;
  for (const LmaLimbAnalysis* a : picture.limbs) {
    all.insert(all.end(), a->ensemble.deviation.begin(), a->ensemble.deviation.end());
  }
  float lo = 0.f, hi = 1.f;
  value_range(all, lo, hi);

  for (int k = 0; k < n_limbs; ++k) {
    const LmaLimbAnalysis& a = *picture.limbs[static_cast<std::size_t>(k)];
    Panel p;
    p.x0 = 10 + k * panel_w + kMargin;
    p.y0 = top;
    p.side = side;
    p.frames = frames;
    p.px_per_frame = px_per_frame;
    canvas.text(p.x0, 30, std::string(limb_name(a.limb)) + ": end score (column means)", kBlack);
    draw_heatmap(canvas, p, a, lo, hi);
    draw_curve(canvas, p, a.end_smooth, a.end_minima, true);
    draw_curve(canvas, p, a.start_smooth, a.start_minima, false);
    canvas.text(p.x0 + side + kGapPx + kCurvePx + 4, p.y0 + side / 2, "start score (row means)", kBlack, 1,
                TextAlign::kCentre, true);
    draw_time_ticks_x(canvas, p.x0, side, p.y0 + side + 1, frames, true);
    canvas.text(p.x0 + side / 2, p.y0 + side + 18, "segment end (s)", kBlack, 1, TextAlign::kCentre);
    for (double t : nice_ticks(0.0, frames / 30.0, 8)) {
      const int y = p.y0 + static_cast<int>(std::lround(t * 30.0 * px_per_frame));
      canvas.line(p.x0 - 5, y, p.x0 - 1, y, kBlack);
      canvas.text(p.x0 - 7, y - 3, tick_label(t, 1.0), kBlack, 1, TextAlign::kRight);
    }
    canvas.text(p.x0 - 40, p.y0 + side / 2, "segment start (s)", kBlack, 1, TextAlign::kCentre, true);
  }

  // Colour legend: low deviation (agreement) is dark.
  const int legend_x = width - 230, legend_y = 12;
  for (int i = 0; i < 150; ++i) canvas.fill_rect(legend_x + i, legend_y, legend_x + i, legend_y + 10, colormap_viridis(i / 149.0));
  canvas.text(legend_x, legend_y + 13, tick_label(lo, (hi - lo) / 4), kBlack);
  canvas.text(legend_x + 150, legend_y + 13, tick_label(hi, (hi - lo) / 4), kBlack, 1, TextAlign::kRight);
  canvas.text(legend_x + 156, legend_y + 2, "deviation", kBlack);

  // Timeline: every limb, the merged result, the truth.
  const int x0 = 10 + kMargin + 60;
  const int span_px = width - x0 - 20;
  int y = timeline_y;
  for (int k = 0; k < n_limbs; ++k) {
    const LmaLimbAnalysis& a = *picture.limbs[static_cast<std::size_t>(k)];
    draw_spans(canvas, x0, span_px, frames, y, a.segments, plot_palette(k), limb_name(a.limb));
    y += kRowPx;
  }
  draw_spans(canvas, x0, span_px, frames, y, picture.merged, Rgb{30, 30, 30}, "merged");
  y += kRowPx;
  if (!picture.truth.empty()) {
    std::vector<Segment> truth;
    for (const TruthMark& t : picture.truth) {
      Segment s;
      s.start_frame30 = t.start_frame30;
      s.end_frame30 = t.end_frame30;
      s.confidence = 1.0;
      truth.push_back(s);
    }
    draw_spans(canvas, x0, span_px, frames, y, truth, kTruth, "truth");
    y += kRowPx;
  }
  draw_time_ticks_x(canvas, x0, span_px, y + 2, frames, true);
  canvas.text(x0 + span_px / 2, y + 18, "time (s)", kBlack, 1, TextAlign::kCentre);
  canvas.write_png(path);
}

}  // namespace labanseg
