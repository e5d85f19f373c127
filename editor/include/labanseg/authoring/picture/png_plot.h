// A small raster plotting helper for reports: an RGB canvas with lines, rectangles and text
// in a built-in 5x7 bitmap font, line plots with axes, ticks, labels and a legend, and
// heatmaps with a colour bar; written as PNG with stb_image_write.
//
// Coordinates are pixels, origin top-left, x right, y down. Nothing here allocates per pixel;
// a canvas owns its pixels (3 bytes per pixel, row-major).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace labanseg {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrey{128, 128, 128};
constexpr Rgb kLightGrey{225, 225, 225};

// The i-th colour of a palette that stays distinguishable for ~8 series.
Rgb plot_palette(int i);
// A perceptually ordered colour map (dark blue -> green -> yellow, like viridis), t in [0, 1].
Rgb colormap_viridis(double t);

enum class TextAlign { kLeft, kCentre, kRight };

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = kWhite);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  Rgb at(int x, int y) const;

  void set(int x, int y, Rgb c);                          // ignores points outside the canvas
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  // inclusive corners, any order
  void rect(int x0, int y0, int x1, int y1, Rgb c);       // outline
  // A straight line between pixel centres, `thickness` pixels wide.
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void dashed_line(double x0, double y0, double x1, double y1, Rgb c, int dash = 6);

  // Text in the 5x7 font (6x8 cells) magnified by `scale`; (x, y) is the top of the text and
  // its left edge, centre or right edge by `align`. `vertical` draws it rotated 90 degrees
  // counter-clockwise (reading bottom to top), (x, y) then being its left edge and the centre,
  // start or end along y by `align`. Characters outside ASCII 32..126 draw as '?'.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1,
            TextAlign align = TextAlign::kLeft, bool vertical = false);
  static int text_width(const std::string& s, int scale = 1);
  static int text_height(int scale = 1) { return 8 * scale; }

  // Writes the canvas as a PNG, atomically (atomic_write.h); throws InputError when the file
  // cannot be written.
  void write_png(const std::string& path) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  Rgb color = kBlack;
  int thickness = 2;
  bool markers = false;  // a small square at each point
};

// A vertical marker line at x (e.g. the K at a curve's apex).
struct PlotMarker {
  double x = 0.0;
  Rgb color = kGrey;
  std::string label;
};

struct LinePlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  bool log_x = false, log_y = false;  // logarithmic axes (positive values only)
  // Axis ranges; when min >= max they come from the data (with a little headroom).
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  int width = 900, height = 560;
};

// Renders axes (box, 1-2-5 ticks with labels, light grid), the series, markers, the title,
// axis labels and a legend (top right) when any series has a label.
Canvas render_line_plot(const LinePlotSpec& spec);

struct HeatmapSpec {
  std::string title, x_label, y_label, value_label;
  int rows = 0, cols = 0;
  std::vector<double> values;  // rows x cols, row-major; non-finite cells draw grey
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // data coordinates of the cell edges
  double v_min = 0, v_max = 0;  // colour range; from the data when v_min >= v_max
  bool y_down = true;           // row 0 at the top
  int width = 900, height = 760;
};

// Renders the cells with colormap_viridis, axes with ticks in data coordinates and a colour bar.
Canvas render_heatmap(const HeatmapSpec& spec);

// Tick positions at 1-2-5 multiples covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A short label for a tick value ("0.25", "1e+04", "120").
std::string tick_label(double v, double step);

}  // namespace labanseg
