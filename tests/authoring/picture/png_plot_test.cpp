// The raster plotting helper: pixels, lines, the bitmap font, ticks, line plots and heatmaps
// written as PNG files that stb reads back.
#include "labanseg/authoring/picture/png_plot.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "labanseg/authoring/io/input_error.h"
#include "test_data.h"

using namespace labanseg;

namespace {

bool same(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

int count_colour(const Canvas& c, Rgb colour, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = c.width() - 1;
  if (y1 < 0) y1 = c.height() - 1;
  int n = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) n += same(c.at(x, y), colour) ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST_CASE("lines, rectangles and clipping on a canvas") {
  Canvas c(20, 10);
  CHECK(same(c.at(3, 3), kWhite));
  c.line(0, 0, 9, 9, kBlack);
  for (int i = 0; i < 10; ++i) CHECK(same(c.at(i, i), kBlack));
  CHECK(same(c.at(5, 4), kWhite));
  c.fill_rect(12, 2, 14, 4, Rgb{255, 0, 0});
  CHECK(count_colour(c, Rgb{255, 0, 0}) == 9);
  c.line(-100, 5, 100, 5, kGrey, 1);  // clipped, never written out of bounds
  CHECK(same(c.at(19, 5), kGrey));
  c.set(-1, -1, kBlack);
  c.set(20, 10, kBlack);
  CHECK(same(c.at(-1, 0), Rgb{}));
  CHECK_THROWS_AS(Canvas(0, 5), std::invalid_argument);
}

TEST_CASE("the bitmap font draws glyphs of the documented size, horizontally and vertically") {
  CHECK(Canvas::text_width("ab", 1) == 11);
  CHECK(Canvas::text_width("ab", 2) == 22);
  CHECK(Canvas::text_height(3) == 24);
  Canvas c(40, 40);
  c.text(2, 2, "1", kBlack);
  // '1' is {0x00, 0x42, 0x7f, 0x40, 0x00}: a full 7-pixel stem in its third column.
  for (int row = 0; row < 7; ++row) CHECK(same(c.at(2 + 2, 2 + row), kBlack));
  CHECK(same(c.at(2, 2), kWhite));
  CHECK(count_colour(c, kBlack) == 10);
  Canvas v(40, 40);
  v.text(5, 30, "1", kBlack, 1, TextAlign::kLeft, true);
  // Rotated counter-clockwise: the stem becomes a horizontal run of 7 pixels.
  int run = 0;
  for (int x = 0; x < 40; ++x) run += same(v.at(x, 30 - 2), kBlack) ? 1 : 0;
  CHECK(run == 7);
  CHECK(count_colour(v, kBlack) == 10);
  Canvas r(60, 20);
  r.text(50, 2, "abc", kBlack, 1, TextAlign::kRight);
  CHECK(count_colour(r, kBlack, 51, 0, 59, 19) == 0);
  CHECK(count_colour(r, kBlack, 33, 0, 50, 19) > 0);
}

TEST_CASE("nice ticks are 1-2-5 multiples covering the range") {
  const std::vector<double> t = nice_ticks(0.0, 1.0, 5);
  REQUIRE(t.size() >= 4);
  CHECK(t.front() == doctest::Approx(0.0));
  CHECK(t.back() == doctest::Approx(1.0));
  CHECK(t[1] - t[0] == doctest::Approx(0.2));
  const std::vector<double> big = nice_ticks(3.0, 4456.0, 6);
  CHECK(big[1] - big[0] == doctest::Approx(1000.0));
  CHECK(tick_label(0.25, 0.05) == "0.25");
  CHECK(tick_label(120.0, 20.0) == "120");
  CHECK(tick_label(2e6, 1e6) == "2e+06");
  CHECK(nice_ticks(1.0, 1.0).empty());
}

TEST_CASE("a line plot has axes, a rising series, a legend, and writes a PNG") {
  LinePlotSpec spec;
  spec.title = "Accuracy";
  spec.x_label = "K";
  spec.y_label = "accuracy";
  spec.width = 400;
  spec.height = 300;
  PlotSeries s;
  s.label = "Time";
  s.color = plot_palette(1);
  for (int k = 1; k <= 10; ++k) {
    s.x.push_back(k);
    s.y.push_back(std::log(static_cast<double>(k)));
  }
  spec.series.push_back(s);
  spec.markers.push_back(PlotMarker{5.0, kGrey, ""});
  const Canvas c = render_line_plot(spec);
  CHECK(c.width() == 400);
  // The series colour appears, rising from bottom left to top right.
  int left_y = -1, right_y = -1;
  for (int y = 0; y < c.height(); ++y) {
    if (left_y < 0 && same(c.at(90, y), s.color)) left_y = y;
    if (right_y < 0 && same(c.at(300, y), s.color)) right_y = y;
  }
  REQUIRE(left_y >= 0);
  REQUIRE(right_y >= 0);
  CHECK(right_y < left_y);
  // The plot box is black along the left axis.
  CHECK(count_colour(c, kBlack, 78, 60, 78, 200) > 100);
  const std::string dir = test::scratch_dir("png_plot");
  c.write_png(dir + "/plot.png");
  std::ifstream in(dir + "/plot.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.size() > 100);
  CHECK(bytes.compare(1, 3, "PNG") == 0);
  CHECK_THROWS_AS(c.write_png(dir + "/no/such/folder/plot.png"), InputError);
}

TEST_CASE("a heatmap maps values through the colour map, grey for missing cells") {
  HeatmapSpec spec;
  spec.rows = 2;
  spec.cols = 2;
  spec.values = {0.0, 1.0, NAN, 0.5};
  spec.width = 300;
  spec.height = 260;
  const Canvas c = render_heatmap(spec);
  const int cx0 = 78 + 20, cx1 = 300 - 110 - 20, cy0 = 20 + 20, cy1 = 260 - 56 - 20;
  CHECK(same(c.at(cx0, cy0), colormap_viridis(0.0)));
  CHECK(same(c.at(cx1, cy0), colormap_viridis(1.0)));
  CHECK(same(c.at(cx0, cy1), kLightGrey));
  CHECK(same(c.at(cx1, cy1), colormap_viridis(0.5)));
  CHECK(same(colormap_viridis(-3.0), colormap_viridis(0.0)));
  spec.values.pop_back();
  CHECK_THROWS_AS(render_heatmap(spec), std::invalid_argument);
}
