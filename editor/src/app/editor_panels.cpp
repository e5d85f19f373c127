// draw_editor_panels, update_editor, the keyboard shortcuts, the project's view state and the
// helpers the panels share (editor_panels.h, panel_common.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "labanseg/editor_panels.h"
#include "panel_common.h"

namespace labanseg {

namespace panels {

ImU32 row_colour(const std::string& limb) {
  if (limb == kRowRightArm) return kRightColour;
  if (limb == kRowLeftArm) return kLeftColour;
  return kMergedColour;
}

ImU32 type_colour(int type, ImU32 fallback) {
  // Tableau 10's hues lightened for a dark background. The first types avoid the sides' blue
  // and red-orange (the viewport's left and right), which come last.
  static constexpr ImU32 kTypes[] = {
      IM_COL32(95, 200, 195, 255),  IM_COL32(240, 200, 80, 255), IM_COL32(250, 160, 185, 255),
      IM_COL32(120, 195, 95, 255),  IM_COL32(185, 135, 210, 255), IM_COL32(245, 150, 55, 255),
      IM_COL32(95, 160, 225, 255),  IM_COL32(235, 95, 95, 255)};
  if (type < 0) return fallback;
  return kTypes[static_cast<std::size_t>(type) % (sizeof kTypes / sizeof kTypes[0])];
}

ImU32 behaviour_colour(int type) {
  static constexpr ImU32 kBehaviours[] = {
      IM_COL32(120, 140, 170, 255), IM_COL32(170, 140, 110, 255), IM_COL32(120, 160, 130, 255),
      IM_COL32(165, 120, 150, 255), IM_COL32(160, 160, 115, 255), IM_COL32(115, 155, 160, 255)};
  return kBehaviours[static_cast<std::size_t>(std::max(0, type)) % (sizeof kBehaviours / sizeof kBehaviours[0])];
}

std::string behaviour_label(int type) {
  const int t = std::max(0, type);
  const std::string letter(1, static_cast<char>('A' + t % 26));
  return t < 26 ? letter : letter + std::to_string(t / 26 + 1);
}

const char* row_label(const std::string& limb) {
  if (limb == kRowRightArm) return "right arm";
  if (limb == kRowLeftArm) return "left arm";
  return "both arms";
}

ImU32 with_alpha(ImU32 colour, float alpha) {
  const ImU32 a = static_cast<ImU32>(std::clamp(alpha, 0.f, 1.f) *
                                     static_cast<float>((colour >> IM_COL32_A_SHIFT) & 0xFF));
  return (colour & ~IM_COL32_A_MASK) | (a << IM_COL32_A_SHIFT);
}

SelectedSpan selected_span(const EditorDocument& doc, const EditorUiState& ui) {
  SelectedSpan s;
  const EditorSelection& sel = ui.selection;
  if (sel.kind == SelectionKind::kProposal) {
    const ProposalSet* set = doc.proposals(sel.method);
    const ProposalRow* row = set ? set->row(sel.limb) : nullptr;
    if (row && sel.index >= 0 && sel.index < static_cast<int>(row->segments.size())) {
      const Segment& seg = row->segments[static_cast<std::size_t>(sel.index)];
      s.valid = true;
      s.start30 = seg.start_frame30;
      s.end30 = seg.end_frame30;
      s.limb = sel.limb;
      s.proposal = &seg;
      s.has_effort = seg.has_effort;
      s.effort = &seg.effort;
    }
  } else if (sel.kind == SelectionKind::kClip) {
    if (const AcceptedClip* c = doc.clip(sel.clip_id)) {
      s.valid = true;
      s.start30 = c->start_frame30;
      s.end30 = c->end_frame30;
      s.limb = c->limb;
      s.clip = c;
      s.has_effort = c->has_effort;
      s.effort = &c->effort;
    }
  } else if (sel.kind == SelectionKind::kSpan) {
    s.valid = true;
    s.start30 = sel.span_start30;
    s.end30 = sel.span_end30;
  }
  return s;
}

void select(EditorDocument& doc, EditorUiState& ui, const EditorSelection& selection, bool play) {
  ui.selection = selection;
  const SelectedSpan s = selected_span(doc, ui);
  if (!s.valid || doc.take() == nullptr) return;
  ui.playhead_s = doc.take()->tracks.time_s(s.start30);
  if (play) {
    ui.playing = true;
    ui.loop_selection = true;
  }
}

int accept_all_of_type(EditorDocument& doc, EditorUiState& ui) {
  const EditorSelection sel = ui.selection;
  const SelectedSpan picked = selected_span(doc, ui);
  if (sel.kind != SelectionKind::kProposal || picked.proposal == nullptr) return 0;
  const int span0 = picked.start30, span1 = picked.end30;
  const int first_new = doc.edits().next_clip_id;
  const int accepted = doc.accept_all_of_type(sel.method, sel.limb, sel.index);
  if (accepted == 0) {
    ui.status = "Nothing to accept: the proposal has no type, or its type's proposals overlap clips";
    return 0;
  }
  int chosen = first_new;
  for (const AcceptedClip& c : doc.clips()) {
    if (c.id >= first_new && c.start_frame30 == span0 && c.end_frame30 == span1) chosen = c.id;
  }
  EditorSelection s;
  s.kind = SelectionKind::kClip;
  s.clip_id = chosen;
  ui.selection = s;
  ui.status = "Accepted " + std::to_string(accepted) + " clips of " + doc.type_name(doc.clip(chosen)->type);
  return accepted;
}

void offer_type_name(const EditorDocument& doc, EditorUiState& ui, int id) {
  ui.type_name_offer = -1;
  const AcceptedClip* c = doc.clip(id);
  if (c == nullptr || c->type < 0) return;
  const bool unnamed = std::any_of(doc.clips().begin(), doc.clips().end(), [&](const AcceptedClip& o) {
    return o.type == c->type && !o.own_name;
  });
  if (!unnamed) return;
  ui.type_name_offer = c->type;
  ui.type_name_offer_name = c->name;
}

void validate_selection(const EditorDocument& doc, EditorUiState& ui) {
  if (ui.selection.kind != SelectionKind::kNone && !selected_span(doc, ui).valid) {
    ui.selection = EditorSelection{};
  }
}

std::string seconds_label(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

std::string native_frame_label(const LoadedTake& take, int frame30) {
  return "f " + std::to_string(take.native_frame(frame30) + 1);
}

void anchor_rect(EditorUiState& ui, const std::string& key, ImVec2 min, ImVec2 max) {
  ui.anchors[key] = ScreenRect{min.x, min.y, max.x, max.y};
}

void anchor_last_item(EditorUiState& ui, const std::string& key) {
  anchor_rect(ui, key, ImGui::GetItemRectMin(), ImGui::GetItemRectMax());
}

bool begin_panel(const char* title, EditorUiState& ui, float fx0, float fy0, float fx1, float fy1) {
  ImGuiWindowFlags flags = 0;
  if (ui.auto_layout) {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    const float top = ui.menu_bar_height;
    const float h = display.y - top;
    const ImVec2 p0(std::floor(fx0 * display.x), std::floor(top + fy0 * h));
    const ImVec2 p1(std::floor(fx1 * display.x), std::floor(top + fy1 * h));
    ImGui::SetNextWindowPos(p0, ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(p1.x - p0.x, p1.y - p0.y), ImGuiCond_Always);
    flags |= ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
             ImGuiWindowFlags_NoBringToFrontOnFocus;
  }
  const bool open = ImGui::Begin(title, nullptr, flags);
  anchor_rect(ui, title, ImGui::GetWindowPos(),
              ImVec2(ImGui::GetWindowPos().x + ImGui::GetWindowSize().x,
                     ImGui::GetWindowPos().y + ImGui::GetWindowSize().y));
  return open;
}

void empty_message(const char* text) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float wrap = std::max(120.f, avail.x - 40.f);
  const ImVec2 size = ImGui::CalcTextSize(text, nullptr, false, wrap);
  const ImVec2 cur = ImGui::GetCursorPos();
  ImGui::SetCursorPos(ImVec2(cur.x + std::max(0.f, (avail.x - size.x) * 0.5f),
                             cur.y + std::max(0.f, (avail.y - size.y) * 0.4f)));
  ImGui::PushStyleColor(ImGuiCol_Text, kMutedText);
  ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + wrap);
  ImGui::TextUnformatted(text);
  ImGui::PopTextWrapPos();
  ImGui::PopStyleColor();
}

}  // namespace panels

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void update_jobs(EditorDocument& doc, EditorUiState& ui, SegmentationJobs& jobs) {
  SegmentationJobs::Result r;
  while (jobs.poll(r)) {
    if (!r.ok) {
      ui.job_error = r.error;
      continue;
    }
    if (r.set.rows.empty()) continue;  // cancelled
    ui.job_error.clear();
    ui.last_job_ms = r.set.compute_ms;
    const bool current = r.set.method == doc.current_method();
    if (doc.set_proposals(std::move(r.set)) && current && ui.pending_change_time_s >= 0.0 &&
        r.generation == doc.params_generation()) {
      ui.last_latency_ms = (now_s() - ui.pending_change_time_s) * 1000.0;
      ui.pending_change_time_s = -1.0;
    }
    panels::validate_selection(doc, ui);
  }

  if (doc.has_take() &&
      (ui.requested_take != doc.take() || ui.requested_generation != doc.params_generation())) {
    const std::string& method = doc.current_method();
    const bool same_take = ui.requested_take == doc.take();
    ui.requested_take = doc.take();
    ui.requested_generation = doc.params_generation();
    if (method_needs_effort_model(method) && ui.effort_model == nullptr) {
      ui.job_error = "method " + method + " needs an Effort model: " + ui.effort_model_message;
    } else {
      // Latency is measured for parameter changes, not for a take's first proposals.
      if (same_take && ui.pending_change_time_s < 0.0) ui.pending_change_time_s = now_s();
      jobs.request(doc.shared_take(), ui.effort_model, method, doc.method_params(method),
                   doc.params_generation());
    }
  }
  ui.job_running = jobs.busy();
  ui.job_progress = jobs.progress();
  ui.job_stage = ui.job_running ? jobs.stage() : "";
  if (!ui.job_running) ui.pending_change_time_s = -1.0;
}

void update_editor(EditorDocument& doc, EditorUiState& ui, SegmentationJobs& jobs, double dt_s) {
  jobs.begin_frame();
  update_jobs(doc, ui, jobs);
  // Playback.
  if (const LoadedTake* take = doc.take()) {
    const double duration = take->duration_s();
    if (ui.playing && duration > 0.0) {
      ui.playhead_s += dt_s * ui.speed;
      const panels::SelectedSpan s = panels::selected_span(doc, ui);
      if (s.valid && ui.loop_selection) {
        const double a = take->tracks.time_s(s.start30), b = take->tracks.time_s(s.end30);
        if (ui.playhead_s > b || ui.playhead_s < a) ui.playhead_s = a;
      } else if (ui.playhead_s > duration) {
        ui.playhead_s = 0.0;
      }
    }
    ui.playhead_s = std::clamp(ui.playhead_s, 0.0, duration);
  }
}

void handle_editor_shortcuts(EditorDocument& doc, EditorUiState& ui) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || !doc.has_take()) return;
  const LoadedTake& take = *doc.take();
  auto pressed = [&](ImGuiKey key) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), true); };
  auto typed = [&](char c) {
    for (ImWchar w : io.InputQueueCharacters) {
      if (w == static_cast<ImWchar>(c) || w == static_cast<ImWchar>(c - 'a' + 'A')) return true;
    }
    return false;
  };
  const bool ctrl = io.KeyCtrl;
  const EditorSelection& sel = ui.selection;

  if (ctrl && pressed(ImGuiKey_Z)) {
    if (io.KeyShift ? doc.redo() : doc.undo()) panels::validate_selection(doc, ui);
    return;
  }
  if (ctrl && pressed(ImGuiKey_Y)) {
    if (doc.redo()) panels::validate_selection(doc, ui);
    return;
  }
  if (ctrl) return;
  if (pressed(ImGuiKey_Space)) ui.playing = !ui.playing;
  if (typed('f')) ui.frame_character = true;
  if (typed('a') && io.KeyShift && sel.kind == SelectionKind::kProposal) {
    panels::accept_all_of_type(doc, ui);
  } else if (typed('a')) {
    int id = 0;
    if (sel.kind == SelectionKind::kProposal) {
      id = doc.accept_proposal(sel.method, sel.limb, sel.index);
    } else if (sel.kind == SelectionKind::kSpan) {
      id = doc.add_clip(sel.span_start30, sel.span_end30);
    }
    if (id != 0) {
      EditorSelection s;
      s.kind = SelectionKind::kClip;
      s.clip_id = id;
      ui.selection = s;
      ui.status = "Accepted " + doc.clip(id)->name;
    }
  }
  if (typed('r') && sel.kind == SelectionKind::kProposal) {
    if (doc.reject_proposal(sel.method, sel.limb, sel.index)) ui.status = "Rejected the proposal";
  }
  if (pressed(ImGuiKey_Delete) || pressed(ImGuiKey_Backspace)) {
    if (sel.kind == SelectionKind::kClip) {
      if (doc.remove_clip(sel.clip_id)) ui.selection = EditorSelection{};
    } else if (sel.kind == SelectionKind::kProposal) {
      doc.reject_proposal(sel.method, sel.limb, sel.index);
    }
  }
  // Arrows: left/right step one native frame (Shift: one second); up/down move the selection
  // to the previous/next segment of its row.
  const double step = io.KeyShift ? 1.0 : 1.0 / take.native_fps();
  if (pressed(ImGuiKey_LeftArrow)) {
    ui.playing = false;
    ui.playhead_s = std::max(0.0, ui.playhead_s - step);
  }
  if (pressed(ImGuiKey_RightArrow)) {
    ui.playing = false;
    ui.playhead_s = std::min(take.duration_s(), ui.playhead_s + step);
  }
  if (pressed(ImGuiKey_Home)) ui.playhead_s = 0.0;
  if (pressed(ImGuiKey_End)) ui.playhead_s = take.duration_s();
  const int dir = pressed(ImGuiKey_DownArrow) ? 1 : pressed(ImGuiKey_UpArrow) ? -1 : 0;
  if (dir != 0) {
    if (sel.kind == SelectionKind::kProposal) {
      const ProposalSet* set = doc.proposals(sel.method);
      const ProposalRow* row = set ? set->row(sel.limb) : nullptr;
      const int n = row ? static_cast<int>(row->segments.size()) : 0;
      if (n > 0) {
        EditorSelection s = sel;
        s.index = std::clamp(sel.index + dir, 0, n - 1);
        panels::select(doc, ui, s, false);
      }
    } else if (sel.kind == SelectionKind::kClip) {
      const int i = doc.clip_index(sel.clip_id);
      const int n = static_cast<int>(doc.clips().size());
      if (i >= 0 && n > 0) {
        EditorSelection s = sel;
        s.clip_id = doc.clips()[static_cast<std::size_t>(std::clamp(i + dir, 0, n - 1))].id;
        panels::select(doc, ui, s, false);
      }
    }
  }
}

void draw_editor_panels(EditorDocument& doc, EditorUiState& ui) {
  ui.anchors.clear();
  panels::validate_selection(doc, ui);
  handle_editor_shortcuts(doc, ui);
  draw_viewport_panel(doc, ui);
  draw_heatmap_panel(doc, ui);
  draw_params_panel(doc, ui);
  draw_effort_panel(doc, ui);
  draw_state_machine_panel(doc, ui);
  draw_timeline_panel(doc, ui);
}

// [SECTION] View state

std::string ui_view_to_json(const EditorUiState& ui) {
  nlohmann::json j;
  j["playhead_s"] = ui.playhead_s;
  j["speed"] = ui.speed;
  j["loop_selection"] = ui.loop_selection;
  j["view_start_s"] = ui.view_start_s;
  j["view_span_s"] = ui.view_span_s;
  j["heatmap_limb"] = ui.heatmap_limb;
  j["heatmap_window_s"] = ui.heatmap_window_s;
  j["show_trails"] = ui.show_trails;
  j["camera"] = {{"target", ui.camera.target},
                 {"yaw_deg", ui.camera.yaw_deg},
                 {"pitch_deg", ui.camera.pitch_deg},
                 {"distance_m", ui.camera.distance_m}};
  const EditorSelection& s = ui.selection;
  const char* kinds[] = {"none", "proposal", "clip", "span"};
  j["selection"] = {{"kind", kinds[static_cast<int>(s.kind)]}, {"method", s.method},
                    {"limb", s.limb},  {"index", s.index},
                    {"clip_id", s.clip_id}, {"span_start30", s.span_start30},
                    {"span_end30", s.span_end30}};
  return j.dump();
}

void ui_view_from_json(const std::string& text, EditorUiState& ui) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return;
  auto get = [&](const nlohmann::json& o, const char* k, auto& out) {
    const auto it = o.find(k);
    if (it == o.end()) return;
    try {
      out = it->get<std::decay_t<decltype(out)>>();
    } catch (const nlohmann::json::exception&) {
    }
  };
  get(j, "playhead_s", ui.playhead_s);
  get(j, "speed", ui.speed);
  get(j, "loop_selection", ui.loop_selection);
  get(j, "view_start_s", ui.view_start_s);
  get(j, "view_span_s", ui.view_span_s);
  get(j, "heatmap_limb", ui.heatmap_limb);
  get(j, "heatmap_window_s", ui.heatmap_window_s);
  get(j, "show_trails", ui.show_trails);
  if (const auto c = j.find("camera"); c != j.end() && c->is_object()) {
    get(*c, "target", ui.camera.target);
    get(*c, "yaw_deg", ui.camera.yaw_deg);
    get(*c, "pitch_deg", ui.camera.pitch_deg);
    get(*c, "distance_m", ui.camera.distance_m);
    ui.frame_character = false;
  }
  if (const auto s = j.find("selection"); s != j.end() && s->is_object()) {
    EditorSelection sel;
    std::string kind;
    get(*s, "kind", kind);
    sel.kind = kind == "proposal" ? SelectionKind::kProposal
               : kind == "clip"   ? SelectionKind::kClip
               : kind == "span"   ? SelectionKind::kSpan
                                  : SelectionKind::kNone;
    get(*s, "method", sel.method);
    get(*s, "limb", sel.limb);
    get(*s, "index", sel.index);
    get(*s, "clip_id", sel.clip_id);
    get(*s, "span_start30", sel.span_start30);
    get(*s, "span_end30", sel.span_end30);
    ui.selection = sel;
  }
}

}  // namespace labanseg
