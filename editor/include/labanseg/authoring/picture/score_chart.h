// A bar chart of one score per method (like the paper's Fig. 7, similarity to manual
// segmentation), written as a PNG for `labanseg eval --chart`.
#pragma once

#include <string>
#include <vector>

namespace labanseg {

struct ScoreBar {
  std::string label;  // method name (ASCII; other characters draw as '?')
  double value = 0.0;
};

// Draws one bar per entry from a zero line (negative scores hang below it), the value above
// each bar, the label under it, and horizontal grid lines; 8-bit RGB, about 120 px per bar.
// Drawn on png_plot.h's canvas and font. Throws InputError naming `path` when the file cannot
// be written; at most 64 bars.
void write_score_chart_png(const std::string& path, const std::string& title,
                           const std::vector<ScoreBar>& bars);

}  // namespace labanseg
