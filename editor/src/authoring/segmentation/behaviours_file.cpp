#include "labanseg/authoring/segmentation/behaviours_file.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/picture/png_plot.h"

namespace labanseg {

NativeBehaviour native_behaviour(const BodyTracks& tracks, const Behaviour& b) {
  NativeBehaviour n;
  const double to_native = tracks.native_fps > 0.0 ? tracks.native_fps / tracks.fps : 1.0;
  const int last = std::max(1, tracks.native_frame_count);
  n.start_frame = std::clamp(static_cast<int>(std::lround(b.start_frame30 * to_native)) + 1, 1, last);
  // The last native frame before the next behaviour's first (behaviours tile the take).
  n.end_frame = std::clamp(static_cast<int>(std::lround((b.end_frame30 + 1) * to_native)), n.start_frame, last);
  const double fps = tracks.native_fps > 0.0 ? tracks.native_fps : tracks.fps;
  n.start_s = (n.start_frame - 1) / fps;
  n.end_s = (n.end_frame - 1) / fps;
  return n;
}

std::string behaviours_to_json(const std::string& take_path, const BodyTracks& tracks,
                               const BehaviourSegmentation& result) {
  nlohmann::json j;
  j["format"] = "labanseg-behaviours";
  j["version"] = 1;
  j["take"] = take_path;
  j["native_fps"] = tracks.native_fps;
  j["native_frames"] = tracks.native_frame_count;
  j["types"] = result.types;
  j["behaviours"] = nlohmann::json::array();
  for (const Behaviour& b : result.behaviours) {
    const NativeBehaviour n = native_behaviour(tracks, b);
    j["behaviours"].push_back({{"start_s", n.start_s},
                               {"end_s", n.end_s},
                               {"start_frame", n.start_frame},
                               {"end_frame", n.end_frame},
                               {"type", b.type},
                               {"type_similarity", b.type_similarity}});
  }
  return j.dump(2) + "\n";
}

void write_behaviours_png(const std::string& path, const std::string& title, const BodyTracks& tracks,
                          const BehaviourSegmentation& result, const std::vector<TruthSpan>& truth) {
  const int n = std::max(1, tracks.frame_count());
  const int left = 90, right = 20, plot_h = 160, row_h = 34, gap = 14;
  const int width = std::clamp(n + left + right, 900, 1900);
  const int rows = truth.empty() ? 1 : 2;
  const int top = 40, axis_h = 36;
  const int height = top + plot_h + gap + rows * (row_h + gap) + axis_h;
  Canvas c(width, height);
  const double px_per_frame = double(width - left - right) / n;
  auto x_of = [&](double frame30) { return left + frame30 * px_per_frame; };
  c.text(left, 12, title, kBlack, 2);

  // Novelty curve with its boundaries.
  const int y0 = top, y1 = top + plot_h;
  c.rect(left, y0, width - right, y1, kGrey);
  c.text(left - 8, y0 + plot_h / 2 - 4, "novelty", kBlack, 1, TextAlign::kRight);
  const double top_value = result.novelty.empty() ? 1.0
                                                  : std::max(1e-9, *std::max_element(result.novelty.begin(), result.novelty.end()));
  for (std::size_t f = 1; f < result.novelty.size(); ++f) {
    c.line(x_of(double(f) - 1), y1 - result.novelty[f - 1] / top_value * (plot_h - 4),
           x_of(double(f)), y1 - result.novelty[f] / top_value * (plot_h - 4), plot_palette(0), 2);
  }
  for (std::size_t k = 1; k < result.behaviours.size(); ++k) {
    const double x = x_of(result.behaviours[k].start_frame30);
    c.dashed_line(x, y0, x, y1, kBlack);
  }

  // Behaviours by type.
  int y = y1 + gap;
  c.text(left - 8, y + row_h / 2 - 4, "behaviours", kBlack, 1, TextAlign::kRight);
  for (const Behaviour& b : result.behaviours) {
    const int bx0 = static_cast<int>(x_of(b.start_frame30)), bx1 = static_cast<int>(x_of(b.end_frame30 + 1)) - 1;
    c.fill_rect(bx0, y, bx1, y + row_h, plot_palette(b.type + 1));
    c.rect(bx0, y, bx1, y + row_h, kWhite);
    c.text((bx0 + bx1) / 2, y + row_h / 2 - 4, "type " + std::to_string(b.type), kWhite, 1, TextAlign::kCentre);
  }

  // Truth by label.
  if (!truth.empty()) {
    y += row_h + gap;
    c.text(left - 8, y + row_h / 2 - 4, "truth", kBlack, 1, TextAlign::kRight);
    std::map<std::string, int> colour;
    const double to30 = tracks.native_fps > 0.0 ? tracks.fps / tracks.native_fps : 1.0;
    for (const TruthSpan& s : truth) {
      const int index = colour.emplace(s.label, static_cast<int>(colour.size())).first->second;
      const int tx0 = static_cast<int>(x_of(s.start_frame * to30)), tx1 = static_cast<int>(x_of((s.end_frame + 1) * to30)) - 1;
      c.fill_rect(tx0, y, tx1, y + row_h, plot_palette(index + 1));
      c.rect(tx0, y, tx1, y + row_h, kWhite);
      c.text((tx0 + tx1) / 2, y + row_h / 2 - 4, s.label, kWhite, 1, TextAlign::kCentre);
    }
  }

  // Time axis, seconds.
  y += row_h + 6;
  const double seconds = n / tracks.fps;
  for (double t : nice_ticks(0.0, seconds, 10)) {
    const double x = x_of(t * tracks.fps);
    c.line(x, y, x, y + 4, kBlack);
    c.text(static_cast<int>(x), y + 8, tick_label(t, seconds / 10.0) + " s", kBlack, 1, TextAlign::kCentre);
  }
  c.write_png(path);
}

}  // namespace labanseg
