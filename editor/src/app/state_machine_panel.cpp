// The state machine panel: accepted clips are states (named after the clips, in take order);
// a graph shows them with their transitions, a table edits the transitions (from, to,
// condition: the clip's end, an Effort element, or a named event). Transitions can be
// suggested from the order in the take.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include "panel_common.h"

namespace labanseg {
namespace {

constexpr ImU32 kNodeFill = IM_COL32(44, 70, 56, 255);
constexpr ImU32 kNodeBorder = IM_COL32(78, 186, 120, 255);
constexpr ImU32 kArrow = IM_COL32(200, 200, 210, 200);

const char* const kEffortValues[] = {"indirect", "direct", "sustained", "sudden", "light", "strong", "free", "bound"};

std::string condition_label(const TransitionCondition& c) {
  switch (c.kind) {
    case ConditionKind::kOnEnd: return "end";
    case ConditionKind::kEffort: return c.value.empty() ? "effort ?" : c.value;
    case ConditionKind::kEvent: return c.value.empty() ? "event ?" : "\"" + c.value + "\"";
  }
  return "";
}

// A transition's label on a dark plate so it stays readable over lines and nodes.
void label_at(ImDrawList* dl, ImVec2 pos, const std::string& text, ImU32 colour) {
  const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
  dl->AddRectFilled(ImVec2(pos.x - 2.f, pos.y - 1.f), ImVec2(pos.x + ts.x + 2.f, pos.y + ts.y + 1.f),
                    IM_COL32(26, 27, 31, 230), 3.f);
  dl->AddText(pos, colour, text.c_str());
}

void arrow_head(ImDrawList* dl, ImVec2 tip, ImVec2 dir, ImU32 colour) {
  const float len = std::sqrt(dir.x * dir.x + dir.y * dir.y);
  if (len < 1e-3f) return;
  const ImVec2 d(dir.x / len, dir.y / len), n(-d.y, d.x);
  dl->AddTriangleFilled(tip, ImVec2(tip.x - d.x * 9 + n.x * 4.5f, tip.y - d.y * 9 + n.y * 4.5f),
                        ImVec2(tip.x - d.x * 9 - n.x * 4.5f, tip.y - d.y * 9 - n.y * 4.5f), colour);
}

void graph(EditorDocument& doc, EditorUiState& ui, float height) {
  const std::vector<AcceptedClip>& clips = doc.clips();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  ImGui::InvisibleButton("##sm_graph", ImVec2(width, height));
  panels::anchor_last_item(ui, "state_graph");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + width, p0.y + height), IM_COL32(26, 27, 31, 255), 4.f);
  if (clips.empty()) {
    const char* t = "Accepted clips become states here.";
    const ImVec2 ts = ImGui::CalcTextSize(t);
    dl->AddText(ImVec2(p0.x + 0.5f * (width - ts.x), p0.y + 0.5f * (height - ts.y)), panels::kMutedText, t);
    return;
  }
  // Layout: a grid in take order, rows wrapping.
  const float node_w = 100.f, node_h = 26.f, gap_x = 30.f, gap_y = 24.f;
  const int cols = std::max(1, static_cast<int>((width - 16.f + gap_x) / (node_w + gap_x)));
  std::map<int, ImVec2> pos;  // node top-left by clip id
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    pos[clips[i].id] = ImVec2(p0.x + 10.f + static_cast<float>(c) * (node_w + gap_x),
                              p0.y + 12.f + static_cast<float>(r) * (node_h + gap_y));
  }
  dl->PushClipRect(p0, ImVec2(p0.x + width, p0.y + height), true);
  const DocumentStateMachine& sm = doc.edits().state_machine;
  const int entry = sm.entry_clip != 0 ? sm.entry_clip : clips.front().id;
  for (const DocumentTransition& t : sm.transitions) {
    const auto a = pos.find(t.from_clip), b = pos.find(t.to_clip);
    if (a == pos.end() || b == pos.end()) continue;
    const ImVec2 ca(a->second.x + node_w * 0.5f, a->second.y + node_h * 0.5f);
    const ImVec2 cb(b->second.x + node_w * 0.5f, b->second.y + node_h * 0.5f);
    const std::string label = condition_label(t.condition);
    const ImU32 col = t.suggested ? kArrow : IM_COL32(255, 214, 64, 230);
    if (std::abs(ca.y - cb.y) < 1.f && cb.x > ca.x && cb.x - ca.x < node_w + gap_x + 1.f) {
      // Neighbours on a row: a straight arrow.
      const ImVec2 s(ca.x + node_w * 0.5f, ca.y), e(cb.x - node_w * 0.5f - 1.f, cb.y);
      dl->AddLine(s, e, col, 1.5f);
      arrow_head(dl, e, ImVec2(e.x - s.x, 0.f), col);
      const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
      if (label != "end") {
        label_at(dl, ImVec2(0.5f * (s.x + e.x) - ts.x * 0.5f, s.y - ts.y - 6.f), label, col);
      }
    } else if (cb.y > ca.y + 1.f && cb.y - ca.y < node_h + gap_y + 1.f) {
      // To the next row (the layout wraps): from the bottom of one to the top of the other.
      const ImVec2 s(ca.x, ca.y + node_h * 0.5f), e(cb.x, cb.y - node_h * 0.5f - 1.f);
      const ImVec2 c1(s.x, s.y + gap_y * 0.8f), c2(e.x, e.y - gap_y * 0.8f);
      dl->AddBezierCubic(s, c1, c2, e, col, 1.5f);
      arrow_head(dl, e, ImVec2(0.f, 1.f), col);
      if (label != "end") {
        const ImVec2 mid(0.5f * (s.x + e.x), 0.5f * (s.y + e.y));
        label_at(dl, ImVec2(mid.x + 4.f, mid.y - ImGui::GetFontSize() * 0.5f), label, col);
      }
    } else {
      // Any other pair: a curve below the nodes.
      const float bend = 26.f + 0.08f * std::abs(cb.x - ca.x);
      const ImVec2 s(ca.x, ca.y + node_h * 0.5f), e(cb.x + (cb.x >= ca.x ? -8.f : 8.f), cb.y + node_h * 0.5f);
      const ImVec2 c1(s.x, s.y + bend), c2(e.x, e.y + bend);
      dl->AddBezierCubic(s, c1, c2, e, col, 1.5f);
      arrow_head(dl, e, ImVec2(e.x - c2.x, e.y - c2.y), col);
      // The label near the start (t = 0.25), clear of the target node.
      const ImVec2 q(0.421875f * s.x + 0.421875f * c1.x + 0.140625f * c2.x + 0.015625f * e.x,
                     0.421875f * s.y + 0.421875f * c1.y + 0.140625f * c2.y + 0.015625f * e.y);
      label_at(dl, ImVec2(q.x + 6.f, q.y - ImGui::GetFontSize() * 0.5f), label, col);
    }
  }
  const panels::SelectedSpan sel = panels::selected_span(doc, ui);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (const AcceptedClip& c : clips) {
    const ImVec2 a = pos[c.id], b(a.x + node_w, a.y + node_h);
    const bool is_sel = sel.clip == &c;
    dl->AddRectFilled(a, b, kNodeFill, 6.f);
    dl->AddRect(a, b, is_sel ? panels::kSelectionColour : kNodeBorder, 6.f, 0, is_sel ? 2.5f : 1.2f);
    if (c.id == entry) {
      dl->AddTriangleFilled(ImVec2(a.x - 9.f, a.y + 7.f), ImVec2(a.x - 9.f, b.y - 7.f), ImVec2(a.x - 2.f, a.y + node_h * 0.5f),
                            panels::kPlayheadColour);
    }
    dl->PushClipRect(ImVec2(a.x + 4.f, a.y), ImVec2(b.x - 4.f, b.y), true);
    const ImVec2 ts = ImGui::CalcTextSize(c.name.c_str());
    dl->AddText(ImVec2(a.x + std::max(6.f, 0.5f * (node_w - ts.x)), a.y + 0.5f * (node_h - ts.y)),
                IM_COL32(230, 240, 232, 255), c.name.c_str());
    dl->PopClipRect();
    if (ImGui::IsItemHovered() && mouse.x >= a.x && mouse.x <= b.x && mouse.y >= a.y && mouse.y <= b.y) {
      ImGui::SetTooltip("%s: %.2f - %.2f s%s", c.name.c_str(), c.start_frame30 / 30.0, c.end_frame30 / 30.0,
                        c.id == entry ? "  (entry state)" : "");
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        EditorSelection s;
        s.kind = SelectionKind::kClip;
        s.clip_id = c.id;
        panels::select(doc, ui, s, ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left));
      }
    }
  }
  dl->PopClipRect();
  const char* key = "grey: when the clip ends   yellow: Effort or event (labelled)";
  dl->AddText(ImVec2(p0.x + 8.f, p0.y + height - ImGui::GetFontSize() - 4.f), panels::kMutedText, key);
}

bool clip_combo(const char* id, const EditorDocument& doc, int& clip_id) {
  const AcceptedClip* current = doc.clip(clip_id);
  bool changed = false;
  if (ImGui::BeginCombo(id, current ? current->name.c_str() : "?")) {
    for (const AcceptedClip& c : doc.clips()) {
      if (ImGui::Selectable(c.name.c_str(), c.id == clip_id)) {
        changed = c.id != clip_id;
        clip_id = c.id;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

void transitions_table(EditorDocument& doc, EditorUiState& ui) {
  // The event name being typed lives here until the field is left (one undo step per edit).
  static std::map<int, std::array<char, 64>> event_buffers;
  static int editing_row = -1;
  const auto& transitions = doc.edits().state_machine.transitions;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingStretchProp;
  const float h = std::max(60.f, ImGui::GetContentRegionAvail().y);
  if (!ImGui::BeginTable("##transitions", 5, flags, ImVec2(0, h))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("from", ImGuiTableColumnFlags_WidthStretch, 1.f);
  ImGui::TableSetupColumn("to", ImGuiTableColumnFlags_WidthStretch, 1.f);
  ImGui::TableSetupColumn("when", ImGuiTableColumnFlags_WidthStretch, 0.8f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 1.f);
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 22.f);
  ImGui::TableHeadersRow();
  int remove = -1;
  for (int i = 0; i < static_cast<int>(transitions.size()); ++i) {
    DocumentTransition t = transitions[static_cast<std::size_t>(i)];
    bool changed = false;
    ImGui::PushID(i);
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1.f);
    changed |= clip_combo("##from", doc, t.from_clip);
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1.f);
    changed |= clip_combo("##to", doc, t.to_clip);
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1.f);
    int kind = static_cast<int>(t.condition.kind);
    const char* kinds[] = {"end", "Effort", "event"};
    if (ImGui::Combo("##kind", &kind, kinds, 3)) {
      t.condition.kind = static_cast<ConditionKind>(kind);
      t.condition.value = t.condition.kind == ConditionKind::kEffort ? "sudden"
                          : t.condition.kind == ConditionKind::kEvent ? "event" : "";
      changed = true;
    }
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1.f);
    if (t.condition.kind == ConditionKind::kEffort) {
      if (ImGui::BeginCombo("##effort", t.condition.value.c_str())) {
        for (const char* v : kEffortValues) {
          if (ImGui::Selectable(v, t.condition.value == v)) {
            changed |= t.condition.value != v;
            t.condition.value = v;
          }
        }
        ImGui::EndCombo();
      }
    } else if (t.condition.kind == ConditionKind::kEvent) {
      std::array<char, 64>& buf = event_buffers[i];
      if (editing_row != i) {
        buf.fill('\0');
        std::strncpy(buf.data(), t.condition.value.c_str(), buf.size() - 1);
      }
      ImGui::InputText("##event", buf.data(), buf.size());
      if (ImGui::IsItemActive()) {
        editing_row = i;
      } else if (editing_row == i) {
        editing_row = -1;
      }
      if (ImGui::IsItemDeactivatedAfterEdit() && buf[0] != '\0') {
        t.condition.value = buf.data();
        changed = true;
      }
    } else {
      ImGui::TextDisabled("-");
    }
    ImGui::TableNextColumn();
    if (ImGui::SmallButton("x")) remove = i;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Remove this transition");
    ImGui::PopID();
    if (changed) {
      t.suggested = false;
      doc.set_transition(i, t);
    }
  }
  ImGui::EndTable();
  if (remove >= 0) doc.remove_transition(remove);
  (void)ui;
}

}  // namespace

void draw_state_machine_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kStateMachineWindow, ui, 0.72f, 0.66f, 1.f, 1.f)) {
    ImGui::End();
    return;
  }
  if (doc.take() == nullptr) {
    empty_message("Accepted clips become the states of an animation state machine.");
    ImGui::End();
    return;
  }
  const SelectedSpan sel = selected_span(doc, ui);
  if (ImGui::SmallButton("Suggest from take order")) {
    const int added = doc.suggest_transitions();
    ui.status = "Suggested " + std::to_string(added) + " transitions";
  }
  anchor_last_item(ui, "suggest_transitions");
  ImGui::SameLine();
  const bool can_add = doc.clips().size() >= 1;
  if (!can_add) ImGui::BeginDisabled();
  if (ImGui::SmallButton("Add transition")) {
    DocumentTransition t;
    const int from = sel.clip ? sel.clip->id : doc.clips().front().id;
    const int i = doc.clip_index(from);
    t.from_clip = from;
    t.to_clip = doc.clips()[static_cast<std::size_t>(std::min(i + 1, static_cast<int>(doc.clips().size()) - 1))].id;
    t.condition = TransitionCondition{ConditionKind::kEvent, "event"};
    doc.add_transition(t);
  }
  if (!can_add) ImGui::EndDisabled();
  ImGui::SameLine();
  if (sel.clip == nullptr) ImGui::BeginDisabled();
  if (ImGui::SmallButton("Set entry")) doc.set_entry_clip(sel.clip->id);
  if (sel.clip == nullptr) ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Make the selected clip the entry state");

  // The graph takes the height its rows need (up to two thirds), the table the rest.
  const float avail = ImGui::GetContentRegionAvail().y;
  const float width = ImGui::GetContentRegionAvail().x;
  const int cols = std::max(1, static_cast<int>((width - 16.f + 30.f) / (100.f + 30.f)));
  const int rows = std::max(1, (static_cast<int>(doc.clips().size()) + cols - 1) / cols);
  const float needed = 12.f + static_cast<float>(rows) * (26.f + 24.f) + ImGui::GetFontSize() + 6.f;
  graph(doc, ui, std::clamp(needed, 80.f, avail * 0.66f));
  transitions_table(doc, ui);
  ImGui::End();
}

}  // namespace labanseg
