// The deviation heatmap (paper Fig. 5): D(a, b) of one arm over a window of the take, start a
// along x and end b along y (up), coloured with viridis (dark = the shift classifiers agree),
// the valid band's edges (20-100 frames at 30 Hz), the start score under the image and the end
// score beside it with their kept minima, the arm's proposals as rings. Hover shows start, end
// and deviation; a click selects that segment (a proposal when one matches) and plays it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "labanseg/authoring/picture/png_plot.h"
#include "panel_common.h"

namespace labanseg {
namespace {

constexpr float kStrip = 40.f;   // score strips
constexpr float kLegend = 64.f;  // colour bar and its labels
constexpr float kAxis = 40.f;    // y tick labels left of the image
constexpr float kBelow = 62.f;   // x tick labels and captions under the start strip

struct Window {
  int a0 = 0;  // first frame (30 Hz) on both axes
  int n = 0;   // frames on each axis
};

int nearest_candidate(const std::vector<int>& c, int f) {
  if (c.empty()) return f;
  const auto it = std::lower_bound(c.begin(), c.end(), f);
  if (it == c.begin()) return *it;
  if (it == c.end()) return c.back();
  return (f - *(it - 1) <= *it - f) ? *(it - 1) : *it;
}

// D of the cell the pixel at (a, b) stands for: the band value, or in a pruned search the
// value of the nearest candidate pair (the blocks of the pruned heatmap).
float cell_value(const LimbHeatmap& h, int a, int b, int* ca = nullptr, int* cb = nullptr) {
  int x = a, y = b;
  if (!h.dense) {
    x = nearest_candidate(h.candidate_frames, a);
    y = nearest_candidate(h.candidate_frames, b);
  }
  if (ca) *ca = x;
  if (cb) *cb = y;
  return h.band.at(x, y);
}

void value_range(const LimbHeatmap& h, float& lo, float& hi) {
  lo = 1e30f;
  hi = -1e30f;
  for (int a = 0; a < h.band.frames(); ++a) {
    for (int len = h.band.min_length(); len <= h.band.max_length(); ++len) {
      const float v = h.band.at(a, a + len - 1);
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (lo > hi) lo = 0.f, hi = 1.f;
  if (hi - lo < 1e-6f) hi = lo + 1e-6f;
}

ImU32 viridis(double t) {
  const Rgb c = colormap_viridis(std::clamp(t, 0.0, 1.0));
  return IM_COL32(c.r, c.g, c.b, 255);
}

// Smoothed score values over frames [a0, a0 + n) with their finite range.
void score_range(const std::vector<float>& s, const Window& w, float& lo, float& hi) {
  lo = 1e30f;
  hi = -1e30f;
  for (int f = w.a0; f < w.a0 + w.n && f < static_cast<int>(s.size()); ++f) {
    if (std::isfinite(s[static_cast<std::size_t>(f)])) {
      lo = std::min(lo, s[static_cast<std::size_t>(f)]);
      hi = std::max(hi, s[static_cast<std::size_t>(f)]);
    }
  }
  if (lo > hi) lo = 0.f, hi = 1.f;
  if (hi - lo < 1e-6f) hi = lo + 1e-6f;
}

}  // namespace

void draw_heatmap_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kHeatmapWindow, ui, 0.45f, 0.f, 0.72f, 0.6f)) {
    ImGui::End();
    return;
  }
  const LoadedTake* take = doc.take();
  const std::string& method = doc.current_method();
  if (take == nullptr) {
    empty_message("The deviation heatmap D(start, end) appears here for the LMA methods.");
    ImGui::End();
    return;
  }
  if (!method_needs_effort_model(method)) {
    empty_message(ui.effort_model
                      ? "The heatmap shows the LMA methods' deviation D(start, end).\n\nChoose lma or lma-paper "
                        "in Parameters to see it."
                      : "The heatmap shows the LMA methods' deviation D(start, end); they need an Effort model, "
                        "and none is loaded.\n\nThe baseline methods work without one.");
    ImGui::End();
    return;
  }
  const ProposalSet* set = doc.proposals(method);
  if (set == nullptr || set->heatmaps.empty()) {
    empty_message(ui.job_running ? "Computing the deviation..." : "No heatmap yet for this method.");
    ImGui::End();
    return;
  }

  // Controls.
  const char* limbs[] = {"Right arm", "Left arm"};
  ui.heatmap_limb = std::clamp(ui.heatmap_limb, 0, static_cast<int>(set->heatmaps.size()) - 1);
  for (int i = 0; i < static_cast<int>(set->heatmaps.size()); ++i) {
    if (i > 0) ImGui::SameLine();
    const Limb l = set->heatmaps[static_cast<std::size_t>(i)].limb;
    ImGui::RadioButton(limbs[l == Limb::kLeftArm ? 1 : 0], &ui.heatmap_limb, i);
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  float window_s = static_cast<float>(ui.heatmap_window_s);
  if (ImGui::SliderFloat("window", &window_s, 4.f, 30.f, "%.0f s")) ui.heatmap_window_s = window_s;
  const LimbHeatmap& h = set->heatmaps[static_cast<std::size_t>(ui.heatmap_limb)];
  const std::string row_name = h.limb == Limb::kLeftArm ? kRowLeftArm : kRowRightArm;
  if (h.dense) {
    ImGui::TextDisabled("dense search: every segment 0.67-3.33 s evaluated");
  } else {
    ImGui::TextDisabled("pruned search: %d candidate boundaries (hand-speed minima)",
                        static_cast<int>(h.candidate_frames.size()));
  }

  // Window around the selection (or the playhead).
  const int frames = h.band.frames();
  const SelectedSpan sel = selected_span(doc, ui);
  const int centre = sel.valid ? (sel.start30 + sel.end30) / 2 : take->frame30_at(ui.playhead_s);
  Window w;
  w.n = std::clamp(static_cast<int>(std::lround(ui.heatmap_window_s * take->tracks.fps)), 40, std::max(40, frames));
  w.n = std::min(w.n, frames);
  w.a0 = std::clamp(centre - w.n / 2, 0, std::max(0, frames - w.n));

  float lo = 0.f, hi = 1.f;
  value_range(h, lo, hi);

  // Image (one texel per 30 Hz frame on each axis; row 0 = the latest end frame).
  const std::uint64_t key = (reinterpret_cast<std::uintptr_t>(set) * 1315423911ULL) ^
                            (set->generation << 40) ^ (static_cast<std::uint64_t>(ui.heatmap_limb) << 36) ^
                            (static_cast<std::uint64_t>(w.a0) << 16) ^ static_cast<std::uint64_t>(w.n) ^
                            static_cast<std::uint64_t>(set->compute_ms * 1000.0) << 8;
  if (ui.renderer != nullptr && (key != ui.heatmap_cache_key || ui.heatmap_texture == nullptr)) {
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w.n) * static_cast<std::size_t>(w.n) * 4);
    for (int j = 0; j < w.n; ++j) {
      const int b = w.a0 + (w.n - 1 - j);
      for (int i = 0; i < w.n; ++i) {
        const int a = w.a0 + i;
        std::uint8_t* px = &rgba[(static_cast<std::size_t>(j) * static_cast<std::size_t>(w.n) + static_cast<std::size_t>(i)) * 4];
        const int len = b - a + 1;
        Rgb c{22, 23, 27};
        if (len >= h.band.min_length() && len <= h.band.max_length()) {
          const float v = cell_value(h, a, b);
          c = std::isfinite(v) ? colormap_viridis((v - lo) / (hi - lo)) : Rgb{58, 60, 66};
        } else if (len > 0 && len < h.band.min_length()) {
          c = Rgb{30, 31, 36};
        }
        px[0] = c.r;
        px[1] = c.g;
        px[2] = c.b;
        px[3] = 255;
      }
    }
    ui.heatmap_texture = ui.renderer->upload_image(1, w.n, w.n, rgba.data());
    ui.heatmap_cache_key = key;
  }

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float title_h = ImGui::GetFontSize() + 4.f;
  const float side =
      std::max(60.f, std::min(avail.x - kStrip - kLegend - kAxis - 4.f, avail.y - kStrip - kBelow - title_h));
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  p0.x += kAxis;
  p0.y += title_h;
  const ImVec2 p1(p0.x + side, p0.y + side);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::SetCursorScreenPos(p0);
  ImGui::InvisibleButton("##heatmap", ImVec2(side, side));
  anchor_last_item(ui, "heatmap_image");
  const bool hovered = ImGui::IsItemHovered();
  if (ui.heatmap_texture != nullptr) {
    dl->AddImage(reinterpret_cast<ImTextureID>(ui.heatmap_texture), p0, p1);
  } else {
    dl->AddRectFilled(p0, p1, IM_COL32(40, 40, 44, 255));
  }
  dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));
  const float px_per_frame = side / static_cast<float>(w.n);
  auto fx = [&](double a) { return p0.x + static_cast<float>(a - w.a0) * px_per_frame; };
  auto fy = [&](double b) { return p1.y - static_cast<float>(b - w.a0 + 1) * px_per_frame; };

  // Band edges and proposals.
  dl->PushClipRect(p0, p1, true);
  for (int len : {h.band.min_length(), h.band.max_length()}) {
    dl->AddLine(ImVec2(fx(w.a0), fy(w.a0 + len - 1) + px_per_frame * 0.5f),
                ImVec2(fx(w.a0 + w.n), fy(w.a0 + w.n + len - 1) + px_per_frame * 0.5f), IM_COL32(255, 255, 255, 110),
                1.f);
  }
  if (const ProposalRow* row = set->row(row_name)) {
    for (const Segment& s : row->segments) {
      const ImVec2 c(fx(s.start_frame30 + 0.5), fy(s.end_frame30) + px_per_frame * 0.5f);
      const bool is_sel = sel.proposal == &s;
      dl->AddCircle(c, is_sel ? 7.f : 4.5f, is_sel ? kPlayheadColour : IM_COL32(255, 255, 255, 220), 16,
                    is_sel ? 2.5f : 1.5f);
    }
  }
  if (sel.valid && sel.proposal == nullptr) {
    const ImVec2 c(fx(sel.start30 + 0.5), fy(sel.end30) + px_per_frame * 0.5f);
    dl->AddCircle(c, 7.f, kPlayheadColour, 16, 2.5f);
  }
  dl->PopClipRect();

  // Axes: ticks every 1, 2 or 4 s; tick labels under the start strip and left of the image.
  const double fps = take->tracks.fps;
  const double step_s = w.n / fps > 16 ? 4.0 : w.n / fps > 8 ? 2.0 : 1.0;
  const float label_y = p1.y + kStrip + 2.f;
  for (double t = std::ceil(w.a0 / fps / step_s) * step_s; t * fps < w.a0 + w.n; t += step_s) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.0f", t);
    const float x = fx(t * fps), y = fy(t * fps) + px_per_frame;
    dl->AddLine(ImVec2(x, p1.y + kStrip - 4.f), ImVec2(x, p1.y + kStrip), IM_COL32(170, 170, 180, 255));
    dl->AddText(ImVec2(x - ImGui::CalcTextSize(buf).x * 0.5f, label_y), kMutedText, buf);
    dl->AddLine(ImVec2(p0.x - 4.f, y), ImVec2(p0.x, y), IM_COL32(170, 170, 180, 255));
    dl->AddText(ImVec2(p0.x - 7.f - ImGui::CalcTextSize(buf).x, y - ImGui::GetFontSize() * 0.5f), kMutedText, buf);
  }
  const ImU32 caption = IM_COL32(205, 205, 215, 255);
  const float caption_y = label_y + ImGui::GetFontSize() + 2.f;
  dl->AddText(ImVec2(p0.x + 0.5f * side - ImGui::CalcTextSize("start a (s)").x * 0.5f, caption_y), caption,
              "start a (s)");
  dl->AddText(ImVec2(p0.x - kAxis, p0.y - title_h), caption, "end b (s)");
  dl->AddText(ImVec2(p1.x + 4.f, p0.y - title_h), kMutedText, "end score");

  // Start score (row means) under the image, end score (column means) to its right.
  auto draw_curve = [&](const std::vector<float>& s, const std::vector<int>& minima, bool vertical) {
    float slo = 0.f, shi = 1.f;
    score_range(s, w, slo, shi);
    const ImVec2 q0 = vertical ? ImVec2(p1.x + 4.f, p0.y) : ImVec2(p0.x, p1.y + 4.f);
    const ImVec2 q1 = vertical ? ImVec2(p1.x + kStrip, p1.y) : ImVec2(p1.x, p1.y + kStrip - 4.f);
    dl->AddRectFilled(q0, q1, IM_COL32(30, 31, 36, 255));
    // The smoothed score over the window; a pruned search has values at candidate frames only,
    // joined by straight lines, each value a dot.
    std::vector<ImVec2> pts;
    for (int f = w.a0; f < w.a0 + w.n && f < static_cast<int>(s.size()); ++f) {
      const float v = s[static_cast<std::size_t>(f)];
      if (!std::isfinite(v)) continue;
      const float u = (v - slo) / (shi - slo);  // 0 low (good) .. 1 high
      pts.push_back(vertical ? ImVec2(q0.x + u * (q1.x - q0.x - 4.f) + 2.f, fy(f) + px_per_frame * 0.5f)
                             : ImVec2(fx(f + 0.5), q1.y - 2.f - u * (q1.y - q0.y - 4.f)));
    }
    dl->PushClipRect(q0, q1, true);
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(225, 225, 232, 230), 0, 1.5f);
    if (!h.dense) {
      for (const ImVec2& p : pts) dl->AddCircleFilled(p, 2.f, IM_COL32(225, 225, 232, 255));
    }
    dl->PopClipRect();
    for (int m : minima) {
      if (m < w.a0 || m >= w.a0 + w.n) continue;
      if (vertical) {
        const float yy = fy(m) + px_per_frame * 0.5f;
        dl->AddTriangleFilled(ImVec2(q0.x, yy - 4.f), ImVec2(q0.x, yy + 4.f), ImVec2(q0.x + 6.f, yy), kPlayheadColour);
      } else {
        const float xx = fx(m + 0.5);
        dl->AddTriangleFilled(ImVec2(xx - 4.f, q1.y), ImVec2(xx + 4.f, q1.y), ImVec2(xx, q1.y - 6.f), kPlayheadColour);
      }
    }
  };
  draw_curve(h.start_smooth, h.start_minima, false);
  draw_curve(h.end_smooth, h.end_minima, true);

  // Legend: the colour bar with its range; dark = low deviation = the classifiers agree.
  const ImVec2 l0(p1.x + kStrip + 10.f, p0.y + 4.f), l1(l0.x + 12.f, p1.y - 4.f);
  const int steps = 48;
  for (int i = 0; i < steps; ++i) {
    const float y0 = l1.y - (l1.y - l0.y) * static_cast<float>(i + 1) / steps;
    const float y1 = l1.y - (l1.y - l0.y) * static_cast<float>(i) / steps;
    dl->AddRectFilled(ImVec2(l0.x, y0), ImVec2(l1.x, y1), viridis((i + 0.5) / steps));
  }
  dl->AddRect(l0, l1, IM_COL32(120, 120, 130, 255));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", hi);
  dl->AddText(ImVec2(l1.x + 4.f, l0.y - 2.f), kMutedText, buf);
  std::snprintf(buf, sizeof buf, "%.2f", lo);
  dl->AddText(ImVec2(l1.x + 4.f, l1.y - ImGui::GetFontSize()), kMutedText, buf);
  const bool deviation = h.quantity == "D(a,b)";
  dl->AddText(ImVec2(l0.x - 4.f, p1.y + 2.f), caption, h.quantity.c_str());
  dl->AddText(ImVec2(l1.x + 4.f, 0.5f * (l0.y + l1.y) - ImGui::GetFontSize()), kMutedText, "low =");
  dl->AddText(ImVec2(l1.x + 4.f, 0.5f * (l0.y + l1.y)), kMutedText, deviation ? "agree" : "likely");
  // Key under the legend.
  const float line = ImGui::GetFontSize() + 2.f;
  dl->AddCircle(ImVec2(p1.x + 12.f, label_y + line * 0.5f), 4.f, IM_COL32(255, 255, 255, 220), 12, 1.5f);
  dl->AddText(ImVec2(p1.x + 20.f, label_y), kMutedText, "proposal");
  dl->AddTriangleFilled(ImVec2(p1.x + 8.f, label_y + line * 1.8f), ImVec2(p1.x + 16.f, label_y + line * 1.8f),
                        ImVec2(p1.x + 12.f, label_y + line * 1.25f), kPlayheadColour);
  dl->AddText(ImVec2(p1.x + 20.f, label_y + line), kMutedText, "kept minimum");
  dl->AddLine(ImVec2(p1.x + 6.f, label_y + line * 2.5f), ImVec2(p1.x + 17.f, label_y + line * 2.5f),
              IM_COL32(225, 225, 232, 230), 1.5f);
  dl->AddText(ImVec2(p1.x + 20.f, label_y + line * 2.f), kMutedText, "score");

  // Hover and click.
  ui.heatmap_hover_a = ui.heatmap_hover_b = -1;
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int a = w.a0 + static_cast<int>((m.x - p0.x) / px_per_frame);
    const int b = w.a0 + static_cast<int>((p1.y - m.y) / px_per_frame);
    int ca = a, cb = b;
    const float v = cell_value(h, a, b, &ca, &cb);
    const bool in_band = h.band.contains(ca, cb);
    ui.heatmap_hover_a = ca;
    ui.heatmap_hover_b = cb;
    dl->AddLine(ImVec2(fx(ca + 0.5), p0.y), ImVec2(fx(ca + 0.5), p1.y), IM_COL32(255, 255, 255, 60));
    dl->AddLine(ImVec2(p0.x, fy(cb) + px_per_frame * 0.5f), ImVec2(p1.x, fy(cb) + px_per_frame * 0.5f),
                IM_COL32(255, 255, 255, 60));
    ImGui::BeginTooltip();
    ImGui::Text("start %.2f s (%s)   end %.2f s (%s)", ca / fps, native_frame_label(*take, ca).c_str(), cb / fps,
                native_frame_label(*take, cb).c_str());
    ImGui::Text("length %.2f s", (cb - ca + 1) / fps);
    if (in_band && std::isfinite(v)) {
      if (h.quantity == "D(a,b)") {
        ImGui::Text("deviation D = %.3f", v);
      } else {
        ImGui::Text("pair score %.3f (0 = the take's best candidate)", v);
      }
      ImGui::TextDisabled("click: select and play this segment");
    } else {
      char band[64];
      std::snprintf(band, sizeof band, "outside the %.2f-%.2f s band", h.band.min_length() / fps, h.band.max_length() / fps);
      ImGui::TextDisabled("%s", in_band ? "not evaluated (pruned search)" : band);
    }
    ImGui::EndTooltip();
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && in_band) {
      EditorSelection s;
      s.kind = SelectionKind::kSpan;
      s.span_start30 = ca;
      s.span_end30 = cb;
      if (const ProposalRow* row = set->row(row_name)) {
        for (std::size_t i = 0; i < row->segments.size(); ++i) {
          const Segment& seg = row->segments[i];
          if (std::abs(seg.start_frame30 - ca) <= 1 && std::abs(seg.end_frame30 - cb) <= 1) {
            s = EditorSelection{};
            s.kind = SelectionKind::kProposal;
            s.method = method;
            s.limb = row_name;
            s.index = static_cast<int>(i);
          }
        }
      }
      select(doc, ui, s, true);
    }
    if (ImGui::GetIO().MouseWheel != 0.f) {
      ui.heatmap_window_s = std::clamp(ui.heatmap_window_s * std::pow(0.85, ImGui::GetIO().MouseWheel), 4.0, 30.0);
    }
  }
  ImGui::SetCursorScreenPos(ImVec2(p0.x - kAxis, p1.y + kStrip + kBelow));
  ImGui::End();
}

}  // namespace labanseg
