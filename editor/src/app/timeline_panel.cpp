// The timeline (Tracy-style rows over one time axis): a ruler in seconds and native frames,
// the playhead, the take's behaviours (lettered by behaviour type), the current method's
// proposal rows (right arm, left arm, both arms merged), the merged rows of the other methods
// run so far, and the accepted clips. The current method's proposals and the clips are coloured
// by motion type (untyped ones by row). Click selects (a behaviour: its span, which A accepts as a clip),
// double-click plays, clip edges drag, the wheel zooms around the mouse, Shift+wheel or a
// middle-drag pans.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panel_common.h"

namespace labanseg {
namespace {

constexpr float kHeaderWidth = 150.f;
constexpr float kRulerHeight = 30.f;
constexpr float kRowHeight = 30.f;
constexpr float kOtherRowHeight = 20.f;
constexpr float kClipRowHeight = 40.f;
constexpr float kBehaviourRowHeight = 24.f;
constexpr float kEdgeGrab = 5.f;

enum class RowKind { kProposals, kBehaviours, kClips };

struct Row {
  RowKind kind = RowKind::kProposals;
  std::string method;  // kProposals only
  std::string limb;
  std::string label;
  float y0 = 0, y1 = 0;
  ImU32 colour = 0;
  std::vector<int> lane;  // per segment: its lane (overlapping segments stack)
  int lanes = 1;
};

// Stacks overlapping segments (a merged row keeps both arms' unmerged segments) into lanes.
void assign_lanes(Row& row, const std::vector<Segment>& segments) {
  std::vector<int> lane_end;
  row.lane.assign(segments.size(), 0);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    int k = 0;
    while (k < static_cast<int>(lane_end.size()) && lane_end[static_cast<std::size_t>(k)] > segments[i].start_frame30) ++k;
    if (k == static_cast<int>(lane_end.size())) lane_end.push_back(0);
    lane_end[static_cast<std::size_t>(k)] = segments[i].end_frame30;
    row.lane[i] = k;
  }
  row.lanes = std::max(1, static_cast<int>(lane_end.size()));
}

struct Mapping {
  float x0 = 0, x1 = 0;
  double t0 = 0, span = 1;
  float x(double t) const { return x0 + static_cast<float>((t - t0) / span) * (x1 - x0); }
  double t(float px) const { return t0 + static_cast<double>(px - x0) / static_cast<double>(x1 - x0) * span; }
};

// A "nice" ruler step (1-2-5 multiples of seconds) for about `target_px` between labels.
double ruler_step(double span_s, float width_px, float target_px) {
  const double raw = span_s * target_px / std::max(1.f, width_px);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

void clamp_view(EditorUiState& ui, double duration) {
  const double min_span = std::min(duration, 0.5);
  ui.view_span_s = std::clamp(ui.view_span_s <= 0.0 ? duration : ui.view_span_s, min_span, std::max(duration, 0.1));
  ui.view_start_s = std::clamp(ui.view_start_s, 0.0, std::max(0.0, duration - ui.view_span_s));
}

void toolbar(EditorDocument& doc, EditorUiState& ui) {
  const LoadedTake& take = *doc.take();
  const double duration = take.duration_s();
  if (ImGui::Button(ui.playing ? "Pause" : "Play", ImVec2(56, 0))) ui.playing = !ui.playing;
  panels::anchor_last_item(ui, "play_button");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##back", ImGuiDir_Left)) {
    ui.playing = false;
    ui.playhead_s = std::max(0.0, ui.playhead_s - 1.0 / take.native_fps());
  }
  ImGui::SameLine();
  if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) {
    ui.playing = false;
    ui.playhead_s = std::min(duration, ui.playhead_s + 1.0 / take.native_fps());
  }
  ImGui::SameLine();
  ImGui::Checkbox("Loop selection", &ui.loop_selection);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  const double speeds[] = {0.25, 0.5, 1.0, 2.0};
  const char* speed_names[] = {"0.25x", "0.5x", "1x", "2x"};
  int speed_index = 2;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(ui.speed - speeds[i]) < 1e-6) speed_index = i;
  }
  if (ImGui::Combo("##speed", &speed_index, speed_names, 4)) ui.speed = speeds[speed_index];
  ImGui::SameLine();
  const int f30 = take.frame30_at(ui.playhead_s);
  ImGui::Text("%7.2f s   frame %d / %d", ui.playhead_s,
              std::clamp(static_cast<int>(std::lround(ui.playhead_s * take.native_fps())), 0,
                         take.native_frame_count() - 1) + 1,
              take.native_frame_count());
  (void)f30;
  ImGui::SameLine();
  const float right = ImGui::GetWindowContentRegionMax().x;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 8.f, right - 150.f));
  if (ImGui::SmallButton("Fit")) {
    ui.view_start_s = 0.0;
    ui.view_span_s = duration;
  }
  ImGui::SameLine();
  if (ImGui::SmallButton(" - ")) ui.view_span_s *= 1.5;
  ImGui::SameLine();
  if (ImGui::SmallButton(" + ")) {
    const double centre = ui.view_start_s + ui.view_span_s * 0.5;
    ui.view_span_s /= 1.5;
    ui.view_start_s = centre - ui.view_span_s * 0.5;
  }
}

void segment_label(ImDrawList* dl, ImVec2 a, ImVec2 b, const char* text, ImU32 colour) {
  const ImVec2 ts = ImGui::CalcTextSize(text);
  if (b.x - a.x < 26.f) return;  // narrower clips show their name in the tooltip
  dl->PushClipRect(a, b, true);
  dl->AddText(ImVec2(a.x + 5.f, 0.5f * (a.y + b.y) - ts.y * 0.5f), colour, text);
  dl->PopClipRect();
}

}  // namespace

void draw_timeline_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kTimelineWindow, ui, 0.f, 0.6f, 0.72f, 1.f)) {
    ImGui::End();
    return;
  }
  const LoadedTake* take = doc.take();
  if (take == nullptr) {
    empty_message("The timeline shows proposals and accepted clips once a take is open.");
    ImGui::End();
    return;
  }
  const double duration = take->duration_s();
  toolbar(doc, ui);
  clamp_view(ui, duration);

  // Rows.
  std::vector<Row> rows;
  const std::string& current = doc.current_method();
  float y = kRulerHeight;
  const BehaviourSegmentation& behaviours = take->behaviours;
  rows.push_back({RowKind::kBehaviours, "", "", "Behaviours", y, y + kBehaviourRowHeight, kMutedText, {}, 1});
  y += kBehaviourRowHeight + 4.f;
  auto add_row = [&](const std::string& method, const ProposalRow* r, const std::string& limb, std::string label,
                     float height, ImU32 colour) {
    Row row{RowKind::kProposals, method, limb, std::move(label), y, 0.f, colour, {}, 1};
    if (r != nullptr) assign_lanes(row, r->segments);
    const float lanes = static_cast<float>(std::min(row.lanes, 3));
    row.y1 = y + height * (lanes == 1.f ? 1.f : 0.62f * lanes);
    y = row.y1 + 2.f;
    rows.push_back(std::move(row));
  };
  if (const ProposalSet* set = doc.proposals(current)) {
    for (const ProposalRow& r : set->rows) {
      const char* what = r.limb == kRowMerged ? "merged" : r.limb == kRowLeftArm ? "left" : "right";
      add_row(current, &r, r.limb, current + "  " + what, kRowHeight, row_colour(r.limb));
    }
  } else {
    add_row(current, nullptr, kRowMerged, current + "  (computing)", kRowHeight, kRejectedColour);
  }
  for (const auto& [method, set] : doc.all_proposals()) {
    if (method == current || set.row(kRowMerged) == nullptr) continue;
    add_row(method, set.row(kRowMerged), kRowMerged, method + "  merged", kOtherRowHeight,
            with_alpha(kMergedColour, 0.6f));
  }
  y += 6.f;
  rows.push_back({RowKind::kClips, "", "", "Accepted clips", y, y + kClipRowHeight, kClipColour, {}, 1});
  y += kClipRowHeight;

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float canvas_h = std::max(avail.y, y + 4.f);
  ImGui::BeginChild("##timeline_canvas", ImVec2(avail.x, avail.y), false,
                    canvas_h > avail.y ? 0 : ImGuiWindowFlags_NoScrollbar);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  ImGui::InvisibleButton("##timeline", ImVec2(width, canvas_h),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle |
                             ImGuiButtonFlags_MouseButtonRight);
  anchor_last_item(ui, "timeline_canvas");
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  ImDrawList* dl = ImGui::GetWindowDrawList();

  Mapping map;
  map.x0 = origin.x + kHeaderWidth;
  map.x1 = origin.x + width - 8.f;
  map.t0 = ui.view_start_s;
  map.span = ui.view_span_s;
  anchor_rect(ui, "timeline_track", ImVec2(map.x0, origin.y), ImVec2(map.x1, origin.y + canvas_h));
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 mouse = io.MousePos;

  // Zoom and pan.
  if (hovered && io.MouseWheel != 0.f && !io.KeyShift) {
    const double tm = map.t(std::clamp(mouse.x, map.x0, map.x1));
    const double factor = std::pow(0.85, static_cast<double>(io.MouseWheel));
    ui.view_span_s *= factor;
    clamp_view(ui, duration);
    ui.view_start_s = tm - (tm - map.t0) * (ui.view_span_s / map.span);
    clamp_view(ui, duration);
  } else if (hovered && (io.MouseWheel != 0.f || io.MouseWheelH != 0.f)) {
    const float w = io.MouseWheelH != 0.f ? io.MouseWheelH : io.MouseWheel;
    ui.view_start_s -= static_cast<double>(w) * ui.view_span_s * 0.1;
    clamp_view(ui, duration);
  }
  if (active && ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.f)) {
    ui.view_start_s -= static_cast<double>(io.MouseDelta.x) / (map.x1 - map.x0) * ui.view_span_s;
    clamp_view(ui, duration);
  }
  map.t0 = ui.view_start_s;
  map.span = ui.view_span_s;

  // Background, ruler.
  dl->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + canvas_h), IM_COL32(24, 25, 29, 255));
  dl->AddRectFilled(ImVec2(map.x0, origin.y), ImVec2(map.x1, origin.y + kRulerHeight), IM_COL32(40, 42, 48, 255));
  const double step = ruler_step(map.span, map.x1 - map.x0, 90.f);
  const double minor = step / 5.0;
  dl->PushClipRect(ImVec2(map.x0, origin.y), ImVec2(map.x1 + 1, origin.y + canvas_h), true);
  for (double t = std::floor(map.t0 / minor) * minor; t <= map.t0 + map.span + minor; t += minor) {
    const float x = map.x(t);
    const bool major = std::abs(std::remainder(t, step)) < minor * 0.25;
    dl->AddLine(ImVec2(x, origin.y + (major ? 12.f : 22.f)), ImVec2(x, origin.y + kRulerHeight),
                IM_COL32(150, 150, 160, 255));
    if (major) {
      dl->AddLine(ImVec2(x, origin.y + kRulerHeight), ImVec2(x, origin.y + canvas_h), IM_COL32(255, 255, 255, 14));
      char buf[48];
      const int native = static_cast<int>(std::lround(t * take->native_fps())) + 1;
      std::snprintf(buf, sizeof buf, step < 1.0 ? "%.1f s" : "%.0f s", t);
      dl->AddText(ImVec2(x + 3.f, origin.y + 1.f), IM_COL32(225, 225, 230, 255), buf);
      std::snprintf(buf, sizeof buf, "%d", native);
      dl->AddText(ImGui::GetFont(), ImGui::GetFontSize() * 0.85f, ImVec2(x + 3.f, origin.y + 14.f),
                  IM_COL32(150, 150, 160, 255), buf);
    }
  }
  dl->PopClipRect();
  dl->AddText(ImVec2(origin.x + 6.f, origin.y + 1.f), kMutedText, "seconds");
  dl->AddText(ImGui::GetFont(), ImGui::GetFontSize() * 0.85f, ImVec2(origin.x + 6.f, origin.y + 14.f), kMutedText,
              "native frame");

  auto lane_y = [&](const Row& row, int lane, float& y0, float& y1) {
    const int lanes = std::min(row.lanes, 3);
    const float h = (row.y1 - row.y0) / static_cast<float>(lanes);
    const int k = std::min(lane, lanes - 1);
    y0 = origin.y + row.y0 + h * static_cast<float>(k);
    y1 = y0 + h;
  };

  // Hit testing.
  struct Hit {
    int row = -1;
    int index = -1;   // segment index, or clip index
    int edge = 0;     // clips: -1 start, +1 end, 2 body
  } hit;
  const float fps30 = static_cast<float>(take->tracks.fps);
  auto seg_x = [&](int f30) { return map.x(static_cast<double>(f30) / fps30); };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Row& row = rows[r];
    const float ry0 = origin.y + row.y0, ry1 = origin.y + row.y1;
    const std::string key = row.kind == RowKind::kClips        ? "row:clips"
                            : row.kind == RowKind::kBehaviours ? "row:behaviours"
                                                               : "row:" + row.method + ":" + row.limb;
    anchor_rect(ui, key, ImVec2(map.x0, ry0), ImVec2(map.x1, ry1));
    if (mouse.y < ry0 || mouse.y > ry1 || mouse.x < map.x0) continue;
    if (row.kind == RowKind::kBehaviours) {
      for (std::size_t i = 0; i < behaviours.behaviours.size(); ++i) {
        const Behaviour& b = behaviours.behaviours[i];
        if (mouse.x >= seg_x(b.start_frame30) && mouse.x <= seg_x(b.end_frame30 + 1)) {
          hit = {static_cast<int>(r), static_cast<int>(i), 0};
        }
      }
    } else if (row.kind == RowKind::kClips) {
      for (std::size_t i = 0; i < doc.clips().size(); ++i) {
        const AcceptedClip& c = doc.clips()[i];
        const float a = seg_x(c.start_frame30), b = seg_x(c.end_frame30 + 1);
        if (std::abs(mouse.x - a) <= kEdgeGrab) hit = {static_cast<int>(r), static_cast<int>(i), -1};
        else if (std::abs(mouse.x - b) <= kEdgeGrab) hit = {static_cast<int>(r), static_cast<int>(i), 1};
        else if (mouse.x > a && mouse.x < b && hit.index < 0) hit = {static_cast<int>(r), static_cast<int>(i), 2};
      }
    } else if (const ProposalSet* set = doc.proposals(row.method)) {
      if (const ProposalRow* pr = set->row(row.limb)) {
        for (std::size_t i = 0; i < pr->segments.size(); ++i) {
          const Segment& s = pr->segments[i];
          float ly0 = 0, ly1 = 0;
          lane_y(row, row.lane[i], ly0, ly1);
          if (mouse.y < ly0 || mouse.y > ly1) continue;
          if (mouse.x >= seg_x(s.start_frame30) && mouse.x <= seg_x(s.end_frame30 + 1)) {
            hit = {static_cast<int>(r), static_cast<int>(i), 0};
          }
        }
      }
    }
  }

  // Clicks.
  const bool on_ruler = mouse.y >= origin.y && mouse.y < origin.y + kRulerHeight && mouse.x >= map.x0;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    if (on_ruler) {
      ui.drag_edge = 3;  // scrubbing
    } else if (hit.row >= 0) {
      const Row& row = rows[static_cast<std::size_t>(hit.row)];
      EditorSelection s;
      if (row.kind == RowKind::kBehaviours) {
        const Behaviour& b = behaviours.behaviours[static_cast<std::size_t>(hit.index)];
        s.kind = SelectionKind::kSpan;
        s.span_start30 = b.start_frame30;
        s.span_end30 = b.end_frame30;
      } else if (row.kind == RowKind::kClips) {
        const AcceptedClip& c = doc.clips()[static_cast<std::size_t>(hit.index)];
        s.kind = SelectionKind::kClip;
        s.clip_id = c.id;
        ui.drag_clip_id = c.id;
        ui.drag_edge = hit.edge;
        ui.drag_start30 = c.start_frame30;
        ui.drag_end30 = c.end_frame30;
        ui.drag_grab_x = mouse.x;
      } else {
        s.kind = SelectionKind::kProposal;
        s.method = row.method;
        s.limb = row.limb;
        s.index = hit.index;
      }
      const bool play = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
      if (!(s == ui.selection) || play) select(doc, ui, s, play);
    } else if (mouse.x >= map.x0) {
      ui.selection = EditorSelection{};
      ui.drag_edge = 3;
    }
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && hit.row >= 0 &&
      rows[static_cast<std::size_t>(hit.row)].kind != RowKind::kBehaviours) {
    const Row& row = rows[static_cast<std::size_t>(hit.row)];
    EditorSelection s;
    if (row.kind == RowKind::kClips) {
      s.kind = SelectionKind::kClip;
      s.clip_id = doc.clips()[static_cast<std::size_t>(hit.index)].id;
    } else {
      s.kind = SelectionKind::kProposal;
      s.method = row.method;
      s.limb = row.limb;
      s.index = hit.index;
    }
    select(doc, ui, s, false);
    ImGui::OpenPopup("##segment_menu");
  }
  if (active && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const int f30 = static_cast<int>(std::lround(map.t(mouse.x) * fps30));
    if (ui.drag_edge == 3) {
      ui.playing = false;
      ui.playhead_s = std::clamp(map.t(mouse.x), 0.0, duration);
    } else if (ui.drag_clip_id != 0 && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.f)) {
      if (const AcceptedClip* c = doc.clip(ui.drag_clip_id)) {
        if (ui.drag_edge == -1) ui.drag_start30 = std::min(f30, c->end_frame30 - 1);
        if (ui.drag_edge == 1) ui.drag_end30 = std::max(f30 - 1, c->start_frame30 + 1);
        if (ui.drag_edge == 2) {
          const int shift = static_cast<int>(std::lround(map.t(mouse.x) * fps30 - map.t(ui.drag_grab_x) * fps30));
          const int len = c->end_frame30 - c->start_frame30;
          ui.drag_start30 = std::clamp(c->start_frame30 + shift, 0, take->frame30_count() - 1 - len);
          ui.drag_end30 = ui.drag_start30 + len;
        }
      }
    }
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    if (ui.drag_clip_id != 0) {
      if (const AcceptedClip* c = doc.clip(ui.drag_clip_id)) {
        if (c->start_frame30 != ui.drag_start30 || c->end_frame30 != ui.drag_end30) {
          doc.set_clip_bounds(ui.drag_clip_id, ui.drag_start30, ui.drag_end30);
          ui.status = "Adjusted " + c->name;
        }
      }
    }
    ui.drag_clip_id = 0;
    ui.drag_edge = 0;
  }
  if (hovered && hit.edge == -1) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  if (hovered && hit.edge == 1) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);

  // Rows.
  const SelectedSpan selected = selected_span(doc, ui);
  for (const Row& row : rows) {
    const float ry0 = origin.y + row.y0, ry1 = origin.y + row.y1;
    dl->AddRectFilled(ImVec2(origin.x, ry0), ImVec2(map.x1, ry1), IM_COL32(34, 36, 41, 255), 3.f);
    dl->AddRectFilled(ImVec2(origin.x + 2.f, ry0 + 3.f), ImVec2(origin.x + 6.f, ry1 - 3.f), row.colour, 2.f);
    dl->PushClipRect(ImVec2(origin.x, ry0), ImVec2(map.x0 - 4.f, ry1), true);
    dl->AddText(ImVec2(origin.x + 12.f, 0.5f * (ry0 + ry1) - ImGui::GetFontSize() * 0.5f),
                IM_COL32(220, 220, 226, 255), row.label.c_str());
    dl->PopClipRect();
    dl->PushClipRect(ImVec2(map.x0, ry0), ImVec2(map.x1, ry1), true);
    if (row.kind == RowKind::kBehaviours) {
      for (const Behaviour& b : behaviours.behaviours) {
        const ImVec2 a(seg_x(b.start_frame30) + 1.f, ry0 + 2.f), e(seg_x(b.end_frame30 + 1) - 1.f, ry1 - 2.f);
        const bool is_sel = selected.valid && selected.proposal == nullptr && selected.clip == nullptr &&
                            selected.start30 == b.start_frame30 && selected.end30 == b.end_frame30;
        dl->AddRectFilled(a, e, with_alpha(behaviour_colour(b.type), 0.85f), 3.f);
        if (is_sel) dl->AddRect(a, e, kSelectionColour, 3.f, 0, 2.f);
        segment_label(dl, a, e, behaviour_label(b.type).c_str(), IM_COL32(16, 18, 22, 255));
      }
    } else if (row.kind == RowKind::kClips) {
      for (const AcceptedClip& c : doc.clips()) {
        int a30 = c.start_frame30, b30 = c.end_frame30;
        if (ui.drag_clip_id == c.id) {
          a30 = ui.drag_start30;
          b30 = ui.drag_end30;
        }
        const ImVec2 a(seg_x(a30), ry0 + 2.f), b(seg_x(b30 + 1), ry1 - 2.f);
        const bool is_sel = selected.clip == &c;
        anchor_rect(ui, "clip:" + std::to_string(c.id), a, b);
        dl->AddRectFilled(a, b, with_alpha(type_colour(c.type, kClipColour), is_sel ? 1.f : 0.8f), 4.f);
        dl->AddRectFilled(ImVec2(a.x, a.y), ImVec2(a.x + 3.f, b.y), IM_COL32(255, 255, 255, 90), 2.f);
        dl->AddRectFilled(ImVec2(b.x - 3.f, a.y), ImVec2(b.x, b.y), IM_COL32(255, 255, 255, 90), 2.f);
        if (is_sel) dl->AddRect(a, b, kSelectionColour, 4.f, 0, 2.f);
        segment_label(dl, a, b, c.name.c_str(), IM_COL32(12, 28, 18, 255));
      }
      if (doc.clips().empty()) {
        dl->AddText(ImVec2(map.x0 + 8.f, 0.5f * (ry0 + ry1) - ImGui::GetFontSize() * 0.5f), kMutedText,
                    "Select a proposal and press A to accept it as a clip");
      }
    } else if (const ProposalSet* set = doc.proposals(row.method)) {
      if (const ProposalRow* pr = set->row(row.limb)) {
        for (std::size_t i = 0; i < pr->segments.size(); ++i) {
          const Segment& s = pr->segments[i];
          const bool rejected = doc.is_rejected(row.method, row.limb, s);
          float ly0 = 0, ly1 = 0;
          lane_y(row, row.lane[i], ly0, ly1);
          const float pad = row.lanes > 1 ? 1.5f : 3.f;
          const ImVec2 a(seg_x(s.start_frame30) + 1.f, ly0 + pad), b(seg_x(s.end_frame30 + 1) - 1.f, ly1 - pad);
          anchor_rect(ui, "seg:" + row.method + ":" + row.limb + ":" + std::to_string(i), a, b);
          const float alpha = 0.45f + 0.5f * static_cast<float>(std::clamp(s.confidence, 0.0, 1.0));
          // Types are numbered per method: only the current method's rows are coloured by them.
          const ImU32 base = row.method == current ? type_colour(s.type, row.colour) : row.colour;
          const ImU32 fill = rejected ? with_alpha(kRejectedColour, 0.5f) : with_alpha(base, alpha);
          dl->AddRectFilled(a, b, fill, 3.f);
          if (rejected) dl->AddLine(ImVec2(a.x, 0.5f * (a.y + b.y)), ImVec2(b.x, 0.5f * (a.y + b.y)), kMutedText);
          if (selected.proposal == &s) dl->AddRect(a, b, kSelectionColour, 3.f, 0, 2.f);
        }
      }
    }
    dl->PopClipRect();
  }

  // Selection band and playhead across all rows.
  dl->PushClipRect(ImVec2(map.x0, origin.y), ImVec2(map.x1 + 1, origin.y + canvas_h), true);
  if (selected.valid) {
    const float a = seg_x(selected.start30), b = seg_x(selected.end30 + 1);
    dl->AddRectFilled(ImVec2(a, origin.y + kRulerHeight - 4.f), ImVec2(b, origin.y + kRulerHeight),
                      IM_COL32(255, 255, 255, 160));
    dl->AddRectFilled(ImVec2(a, origin.y + kRulerHeight), ImVec2(b, origin.y + y), IM_COL32(255, 255, 255, 16));
  }
  const float px = map.x(ui.playhead_s);
  dl->AddLine(ImVec2(px, origin.y), ImVec2(px, origin.y + y), kPlayheadColour, 2.f);
  dl->AddTriangleFilled(ImVec2(px - 6.f, origin.y), ImVec2(px + 6.f, origin.y), ImVec2(px, origin.y + 8.f),
                        kPlayheadColour);
  dl->PopClipRect();

  // Hover tooltip.
  if (hovered && hit.row >= 0 && !active) {
    const Row& row = rows[static_cast<std::size_t>(hit.row)];
    int a30 = 0, b30 = 0;
    std::string title, detail, hint;
    if (row.kind == RowKind::kBehaviours) {
      const Behaviour& b = behaviours.behaviours[static_cast<std::size_t>(hit.index)];
      a30 = b.start_frame30;
      b30 = b.end_frame30;
      title = "behaviour " + behaviour_label(b.type) + "  (" + std::to_string(hit.index + 1) + " of " +
              std::to_string(behaviours.behaviours.size()) + ")";
      char buf[96];
      std::snprintf(buf, sizeof buf, "similarity to its type %.2f", b.type_similarity);
      detail = buf;
      hint = "one activity; the same letter = the same activity   A accepts it as a clip";
    } else if (row.kind == RowKind::kClips) {
      const AcceptedClip& c = doc.clips()[static_cast<std::size_t>(hit.index)];
      a30 = c.start_frame30;
      b30 = c.end_frame30;
      title = c.name + "  (" + c.method + ", " + row_label(c.limb) + ")";
      char buf[160];
      std::snprintf(buf, sizeof buf, "confidence %.2f%s%s", c.confidence, c.type >= 0 ? "   type " : "",
                    c.type >= 0 ? doc.type_name(c.type).c_str() : "");
      detail = buf;
      hint = "drag the edges to adjust; Delete removes";
    } else {
      const Segment& s = doc.proposals(row.method)->row(row.limb)->segments[static_cast<std::size_t>(hit.index)];
      a30 = s.start_frame30;
      b30 = s.end_frame30;
      title = row.method + "  " + row_label(row.limb) + "  #" + std::to_string(hit.index + 1);
      char buf[160];
      if (s.type >= 0) {
        std::snprintf(buf, sizeof buf, "confidence %.2f   motion type %d (similarity %.2f)", s.confidence,
                      s.type, s.type_similarity);
      } else {
        std::snprintf(buf, sizeof buf, "confidence %.2f", s.confidence);
      }
      detail = buf;
      hint = "A accept   Shift+A accept all of its type   R reject   double-click plays";
    }
    ImGui::BeginTooltip();
    ImGui::TextUnformatted(title.c_str());
    ImGui::Text("%.2f - %.2f s  (%.2f s)   frames %d - %d", a30 / static_cast<double>(fps30),
                b30 / static_cast<double>(fps30), (b30 - a30) / static_cast<double>(fps30),
                take->native_frame(a30) + 1, take->native_frame(b30) + 1);
    ImGui::TextUnformatted(detail.c_str());
    ImGui::TextDisabled("%s", hint.c_str());
    ImGui::EndTooltip();
  }

  if (ImGui::BeginPopup("##segment_menu")) {
    const EditorSelection sel = ui.selection;
    if (sel.kind == SelectionKind::kProposal) {
      if (ImGui::MenuItem("Accept as clip", "A")) {
        if (const int id = doc.accept_proposal(sel.method, sel.limb, sel.index)) {
          EditorSelection s;
          s.kind = SelectionKind::kClip;
          s.clip_id = id;
          ui.selection = s;
        }
      }
      const int same_type = static_cast<int>(doc.proposals_of_type(sel.method, sel.limb, sel.index).size());
      const std::string all = "Accept all of this type (" + std::to_string(same_type) + ")";
      if (ImGui::MenuItem(all.c_str(), "Shift+A", false, same_type > 0)) panels::accept_all_of_type(doc, ui);
      if (ImGui::MenuItem("Reject", "R")) doc.reject_proposal(sel.method, sel.limb, sel.index);
      if (ImGui::MenuItem("Restore")) doc.unreject_proposal(sel.method, sel.limb, sel.index);
    } else if (sel.kind == SelectionKind::kClip) {
      if (ImGui::MenuItem("Delete clip", "Delete")) {
        doc.remove_clip(sel.clip_id);
        ui.selection = EditorSelection{};
      }
    }
    if (ImGui::MenuItem("Play", "double-click")) select(doc, ui, ui.selection, true);
    ImGui::EndPopup();
  }

  ImGui::EndChild();
  ImGui::End();
}

}  // namespace labanseg
