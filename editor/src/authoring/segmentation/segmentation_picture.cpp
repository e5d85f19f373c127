#include "labanseg/authoring/segmentation/segmentation_picture.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/picture/png_plot.h"

namespace labanseg {
namespace {

constexpr int kMargin = 56;       // left/bottom room for tick labels (px)
constexpr int kCurvePx = 70;      // height of a limb's score strip
constexpr int kGapPx = 8;
constexpr int kRowPx = 22;        // one timeline row
constexpr int kBandRowPx = 2;     // pixels per segment length (30 Hz frame) in the band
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

// Every row of the picture shares one time axis: x = time in the take.
struct TimeAxis {
  int x0 = 0;            // pixel of frame 0
  double px_per_frame = 1.0;
  int px(double frame) const { return x0 + static_cast<int>(std::floor(frame * px_per_frame)); }
};

void draw_time_ticks(Canvas& canvas, const TimeAxis& axis, int frames, int y, bool labels) {
  const double seconds = frames / 30.0;
  for (double t : nice_ticks(0.0, seconds, 12)) {
    const int x = axis.px(t * 30.0);
    canvas.line(x, y, x, y + 4, kBlack);
    if (labels) canvas.text(x, y + 6, tick_label(t, 1.0), kBlack, 1, TextAlign::kCentre);
  }
}

// The valid band sheared to the time axis: x = segment start, y = segment length (20 frames at
// the top, 100 at the bottom), colour = deviation. A whole motion [a, b] is a dark spot at
// (a, b - a + 1); the truth spans are ringed in white so one sees whether the dark spots sit
// on them, the limb's segments are marked with red crosses.
void draw_band(Canvas& canvas, const TimeAxis& axis, int y0, const LmaLimbAnalysis& a, float lo, float hi,
               const std::vector<TruthMark>& truth) {
  const SegmentBand& band = a.band;
  const int lengths = band.width();
  const int frames = band.frames();
  const int x1 = axis.px(frames) - 1;
  canvas.fill_rect(axis.x0, y0, x1, y0 + lengths * kBandRowPx - 1, kOffBand);
  // Evaluated candidates: the dense search fills the band; the pruned one leaves isolated
  // points, drawn as blocks big enough to see.
  const bool sparse = a.candidates.size() < static_cast<std::size_t>(frames) * static_cast<std::size_t>(lengths) / 4;
  const int dot = sparse ? 2 : 0;
  for (int first = 0; first < frames; ++first) {
    for (int len = band.min_length(); len <= band.max_length(); ++len) {
      const int last = first + len - 1;
      if (!band.contains(first, last)) continue;
      const float v = band.at(first, last);
      if (!std::isfinite(v)) continue;
      const int x = axis.px(first), y = y0 + (len - band.min_length()) * kBandRowPx;
      const int w = std::max(1, axis.px(first + 1) - x);
      canvas.fill_rect(x - dot, y - dot, x + w - 1 + dot, y + kBandRowPx - 1 + dot,
                       colormap_viridis((v - lo) / (hi - lo)));
    }
  }
  for (const TruthMark& t : truth) {
    const int len = t.end_frame30 - t.start_frame30 + 1;
    if (len < band.min_length() || len > band.max_length()) continue;
    const int x = axis.px(t.start_frame30), y = y0 + (len - band.min_length()) * kBandRowPx;
    canvas.rect(x - 4, y - 4, x + 4, y + 4, kWhite);
  }
  for (const Segment& s : a.segments) {
    const int len = s.end_frame30 - s.start_frame30 + 1;
    const int x = axis.px(s.start_frame30), y = y0 + (len - band.min_length()) * kBandRowPx;
    canvas.line(x - 3, y - 3, x + 3, y + 3, kMinimum);
    canvas.line(x - 3, y + 3, x + 3, y - 3, kMinimum);
  }
  canvas.rect(axis.x0 - 1, y0 - 1, x1 + 1, y0 + lengths * kBandRowPx, kGrey);
  // Length axis in seconds.
  for (double t : nice_ticks(band.min_length() / 30.0, band.max_length() / 30.0, 4)) {
    const int y = y0 + static_cast<int>(std::lround((t * 30.0 - band.min_length()) * kBandRowPx));
    if (y < y0 || y > y0 + lengths * kBandRowPx) continue;
    canvas.line(axis.x0 - 5, y, axis.x0 - 1, y, kBlack);
    canvas.text(axis.x0 - 7, y - 3, tick_label(t, 0.5), kBlack, 1, TextAlign::kRight);
  }
  canvas.text(axis.x0 - 44, y0 + lengths * kBandRowPx / 2, "length (s)", kBlack, 1, TextAlign::kCentre, true);
}

// The start score (row means) and end score (column means) after smoothing, on the time axis,
// with their kept minima as ticks below the strip: low = a boundary.
void draw_scores(Canvas& canvas, const TimeAxis& axis, int y0, int frames, const LmaLimbAnalysis& a) {
  const int x1 = axis.px(frames) - 1;
  canvas.rect(axis.x0 - 1, y0 - 1, x1 + 1, y0 + kCurvePx, kLightGrey);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const std::vector<float>* score : {&a.start_smooth, &a.end_smooth}) {
    for (float v : *score) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  const Rgb start_colour = plot_palette(0), end_colour = plot_palette(1);
  auto curve = [&](const std::vector<float>& score, const std::vector<int>& minima, Rgb c, int tick_row) {
    for (int m : minima) {
      const int x = axis.px(m);
      canvas.fill_rect(x, y0 + kCurvePx + 2 + tick_row * 6, x + 1, y0 + kCurvePx + 6 + tick_row * 6, c);
    }
    if (!(hi > lo)) return;
    double prev_x = -1, prev_y = 0;
    // The pruned search scores only its candidate frames: join them across the gaps.
    for (std::size_t f = 0; f < score.size(); ++f) {
      if (!std::isfinite(score[f])) continue;
      const double x = axis.px(static_cast<double>(f));
      const double y = y0 + 2 + (1.0 - (score[f] - lo) / (hi - lo)) * (kCurvePx - 4);
      if (prev_x >= 0) canvas.line(prev_x, prev_y, x, y, c);
      prev_x = x;
      prev_y = y;
    }
  };
  curve(a.start_smooth, a.start_minima, start_colour, 0);
  curve(a.end_smooth, a.end_minima, end_colour, 1);
  canvas.text(x1 - 4, y0 + 4, "start score", start_colour, 1, TextAlign::kRight);
  canvas.text(x1 - 4, y0 + 14, "end score", end_colour, 1, TextAlign::kRight);
}

void draw_spans(Canvas& canvas, const TimeAxis& axis, int frames, int y, const std::vector<Segment>& segments,
                Rgb color, const std::string& label) {
  canvas.text(axis.x0 - 6, y + 6, label, kBlack, 1, TextAlign::kRight);
  canvas.fill_rect(axis.x0, y + kRowPx / 2, axis.px(frames) - 1, y + kRowPx / 2, kLightGrey);
  for (const Segment& s : segments) {
    const int a = axis.px(s.start_frame30);
    const int b = axis.px(s.end_frame30 + 1) - 1;
    // Confidence shades the bar: pale = unsure.
    const double w = 0.35 + 0.65 * std::clamp(s.confidence, 0.0, 1.0);
    const Rgb c{static_cast<std::uint8_t>(255 - (255 - color.r) * w),
                static_cast<std::uint8_t>(255 - (255 - color.g) * w),
                static_cast<std::uint8_t>(255 - (255 - color.b) * w)};
    canvas.fill_rect(a, y + 3, std::max(a + 1, b), y + kRowPx - 4, c);
    // A darker outline, so that back-to-back segments (a shared boundary frame) show their cut.
    const Rgb edge{static_cast<std::uint8_t>(color.r * 0.5), static_cast<std::uint8_t>(color.g * 0.5),
                   static_cast<std::uint8_t>(color.b * 0.5)};
    canvas.rect(a, y + 3, std::max(a + 1, b), y + kRowPx - 4, edge);
  }
}

// Truth spans on two alternating rows (hand-made spans often overlap), labelled when the bar
// is wide enough for the label.
void draw_truth(Canvas& canvas, const TimeAxis& axis, int frames, int y, const std::vector<TruthMark>& truth) {
  canvas.text(axis.x0 - 6, y + kRowPx - 2, "truth", kBlack, 1, TextAlign::kRight);
  canvas.fill_rect(axis.x0, y + kRowPx, axis.px(frames) - 1, y + kRowPx, kLightGrey);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const TruthMark& t = truth[i];
    const int row_y = y + static_cast<int>(i % 2) * kRowPx;
    const int a = axis.px(t.start_frame30), b = std::max(a + 1, axis.px(t.end_frame30 + 1) - 1);
    canvas.fill_rect(a, row_y + 3, b, row_y + kRowPx - 4, Rgb{90, 90, 90});
    canvas.rect(a, row_y + 3, b, row_y + kRowPx - 4, kTruth);
    if (!t.label.empty() && Canvas::text_width(t.label) + 4 < b - a) {
      canvas.text(a + 3, row_y + 7, t.label, kWhite);
    }
  }
}

}  // namespace

void write_segmentation_png(const std::string& path, const SegmentationPicture& picture) {
  if (picture.limbs.empty()) throw InputError::in_file(path, "no limb analysis to draw");
  const int frames = picture.limbs.front()->band.frames();
  // Long takes are squeezed to the width limit; short ones get up to 4 px per 30 Hz frame.
  const int plot_w = std::clamp(frames * 4, 600, std::max(600, picture.max_width_px - kMargin - 130));
  TimeAxis axis;
  axis.x0 = 10 + kMargin + 60;
  axis.px_per_frame = static_cast<double>(plot_w) / frames;
  const int width = axis.x0 + plot_w + 30;
  const int n_limbs = static_cast<int>(picture.limbs.size());
  const int band_px = picture.limbs.front()->band.width() * kBandRowPx;
  const int limb_px = 18 + band_px + kGapPx + kCurvePx + 20;
  const int rows = n_limbs + 1 + (picture.truth.empty() ? 0 : 2);
  const int top = 48;
  const int timeline_y = top + n_limbs * limb_px + 10;
  const int height = timeline_y + rows * kRowPx + 40;
  Canvas canvas(width, height);
  canvas.text(10, 8, picture.title, kBlack, 2);

  // Colour range from what the bands hold (the deviation, or a method's rescaled score).
  std::vector<float> all;
  for (const LmaLimbAnalysis* a : picture.limbs) {
    for (const CandidateSpan& c : a->candidates) {
      if (a->band.contains(c.first, c.last)) all.push_back(a->band.at(c.first, c.last));
    }
  }
  float lo = 0.f, hi = 1.f;
  value_range(all, lo, hi);

  for (int k = 0; k < n_limbs; ++k) {
    const LmaLimbAnalysis& a = *picture.limbs[static_cast<std::size_t>(k)];
    const int y = top + k * limb_px;
    canvas.text(axis.x0, y, std::string(limb_name(a.limb)) + ": " + picture.band_quantity +
                                " of every candidate (start, length) in the valid band; dark = more likely a "
                                "motion (white squares: truth spans, red crosses: this limb's segments)",
                kBlack);
    draw_band(canvas, axis, y + 14, a, lo, hi, picture.truth);
    draw_scores(canvas, axis, y + 14 + band_px + kGapPx, frames, a);
  }

  // Colour legend: low deviation (agreement) is dark.
  const int legend_x = width - 180 - Canvas::text_width(picture.band_quantity), legend_y = 12;
  for (int i = 0; i < 150; ++i) canvas.fill_rect(legend_x + i, legend_y, legend_x + i, legend_y + 10, colormap_viridis(i / 149.0));
  canvas.text(legend_x, legend_y + 13, tick_label(lo, (hi - lo) / 4), kBlack);
  canvas.text(legend_x + 150, legend_y + 13, tick_label(hi, (hi - lo) / 4), kBlack, 1, TextAlign::kRight);
  canvas.text(legend_x + 156, legend_y + 2, picture.band_quantity, kBlack);

  // Timeline: every limb, the merged result, the truth.
  int y = timeline_y;
  for (int k = 0; k < n_limbs; ++k) {
    const LmaLimbAnalysis& a = *picture.limbs[static_cast<std::size_t>(k)];
    draw_spans(canvas, axis, frames, y, a.segments, plot_palette(k + 2), limb_name(a.limb));
    y += kRowPx;
  }
  draw_spans(canvas, axis, frames, y, picture.merged, Rgb{30, 30, 30}, "merged");
  y += kRowPx;
  if (!picture.truth.empty()) {
    draw_truth(canvas, axis, frames, y, picture.truth);
    y += 2 * kRowPx;
  }
  draw_time_ticks(canvas, axis, frames, y + 2, true);
  canvas.text(axis.x0 + plot_w / 2, y + 18, "time (s)", kBlack, 1, TextAlign::kCentre);
  canvas.write_png(path);
}

}  // namespace labanseg
