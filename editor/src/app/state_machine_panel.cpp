// The state machine panel: accepted clips are states (named after the clips, in take order),
// or, as suggested for motion types, one state per type whose clips are its variations, played
// in order or at random (the animator's choice per type); a graph shows the states with their
// transitions, a table edits the transitions (from, to, condition: the clip's end, an Effort
// element, or a named event) or, per type, each state's variations and order. Transitions can
// be suggested from the order in the take.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// What the graph draws: states as nodes laid out in take order, transitions as arrows.
struct GraphNode {
  std::string label;
  int select_clip = 0;  // clip selected by a click (a type state: its first variation)
  int variations = 1;
  ImU32 accent = kNodeBorder;
  bool entry = false;
  std::string tooltip;
};
struct GraphEdge {
  int from = 0, to = 0;  // node indices
  std::string label;     // "end", an Effort element, an event
  bool highlighted = false;  // drawn yellow: made by hand (per clip) or not on the clip's end (per type)
};

// One node per clip, the document's transitions between them.
void clip_graph(const EditorDocument& doc, std::vector<GraphNode>& nodes, std::vector<GraphEdge>& edges) {
  const std::vector<AcceptedClip>& clips = doc.clips();
  const DocumentStateMachine& sm = doc.edits().state_machine;
  const int entry = sm.entry_clip != 0 ? sm.entry_clip : clips.front().id;
  for (const AcceptedClip& c : clips) {
    char tip[256];
    std::snprintf(tip, sizeof tip, "%s: %.2f - %.2f s%s", c.name.c_str(), c.start_frame30 / 30.0, c.end_frame30 / 30.0,
                  c.id == entry ? "  (entry state)" : "");
    nodes.push_back({c.name, c.id, 1, panels::type_colour(c.type, kNodeBorder), c.id == entry, tip});
  }
  for (const DocumentTransition& t : sm.transitions) {
    const int from = doc.clip_index(t.from_clip), to = doc.clip_index(t.to_clip);
    if (from >= 0 && to >= 0) edges.push_back({from, to, condition_label(t.condition), !t.suggested});
  }
}

// One node per state of the document's machine (one per motion type), its transitions.
void type_graph(const EditorDocument& doc, std::vector<GraphNode>& nodes, std::vector<GraphEdge>& edges) {
  const StateMachine m = doc.state_machine();
  const std::vector<AcceptedClip>& clips = doc.clips();
  for (std::size_t i = 0; i < m.states.size(); ++i) {
    const StateMachineState& st = m.states[i];
    const std::vector<int> variations = st.clips();
    std::string tip = st.name + ": " + std::to_string(variations.size()) + " variation" +
                      (variations.size() == 1 ? "" : "s") + ", " + variation_order_name(st.order) + "\n";
    for (int v : variations) tip += "  " + clips[static_cast<std::size_t>(v)].name + "\n";
    if (static_cast<int>(i) == m.initial) tip += "(entry state)";
    nodes.push_back({st.name, clips[static_cast<std::size_t>(st.clip)].id, static_cast<int>(variations.size()),
                     panels::type_colour(st.type, kNodeBorder), static_cast<int>(i) == m.initial, tip});
  }
  for (const StateMachineTransition& t : m.transitions) {
    edges.push_back({t.from, t.to, condition_label(t.condition), t.condition.kind != ConditionKind::kOnEnd});
  }
}

constexpr float kNodeW = 100.f, kNodeH = 26.f, kGapX = 30.f, kGapY = 24.f;

int graph_columns(float width) { return std::max(1, static_cast<int>((width - 16.f + kGapX) / (kNodeW + kGapX))); }

void graph(EditorDocument& doc, EditorUiState& ui, float height) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  ImGui::InvisibleButton("##sm_graph", ImVec2(width, height));
  panels::anchor_last_item(ui, "state_graph");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + width, p0.y + height), IM_COL32(26, 27, 31, 255), 4.f);
  if (doc.clips().empty()) {
    const char* t = "Accepted clips become states here.";
    const ImVec2 ts = ImGui::CalcTextSize(t);
    dl->AddText(ImVec2(p0.x + 0.5f * (width - ts.x), p0.y + 0.5f * (height - ts.y)), panels::kMutedText, t);
    return;
  }
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  const bool by_type = doc.edits().state_machine.states_by_type;
  if (by_type) {
    type_graph(doc, nodes, edges);
  } else {
    clip_graph(doc, nodes, edges);
  }
  // Layout: a grid in take order, rows wrapping.
  const float node_w = kNodeW, node_h = kNodeH, gap_x = kGapX, gap_y = kGapY;
  const int cols = graph_columns(width);
  std::vector<ImVec2> pos;  // node top-left
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    pos.emplace_back(p0.x + 10.f + static_cast<float>(c) * (node_w + gap_x),
                     p0.y + 12.f + static_cast<float>(r) * (node_h + gap_y));
  }
  dl->PushClipRect(p0, ImVec2(p0.x + width, p0.y + height), true);
  for (const GraphEdge& t : edges) {
    const ImVec2 a = pos[static_cast<std::size_t>(t.from)], b = pos[static_cast<std::size_t>(t.to)];
    const ImVec2 ca(a.x + node_w * 0.5f, a.y + node_h * 0.5f);
    const ImVec2 cb(b.x + node_w * 0.5f, b.y + node_h * 0.5f);
    const std::string& label = t.label;
    const ImU32 col = t.highlighted ? IM_COL32(255, 214, 64, 230) : kArrow;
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
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const GraphNode& n = nodes[i];
    const ImVec2 a = pos[i], b(a.x + node_w, a.y + node_h);
    const bool is_sel = sel.clip != nullptr && sel.clip->id == n.select_clip;
    panels::anchor_rect(ui, "state:" + std::to_string(i), a, b);
    // A state with variations: a stack of cards, one offset shadow per extra variation (up to 2).
    for (int k = std::min(n.variations - 1, 2); k >= 1; --k) {
      const float d = 3.f * static_cast<float>(k);
      dl->AddRectFilled(ImVec2(a.x + d, a.y - d), ImVec2(b.x + d, b.y - d), kNodeFill, 6.f);
      dl->AddRect(ImVec2(a.x + d, a.y - d), ImVec2(b.x + d, b.y - d), panels::with_alpha(n.accent, 0.6f), 6.f);
    }
    dl->AddRectFilled(a, b, kNodeFill, 6.f);
    dl->AddRect(a, b, is_sel ? panels::kSelectionColour : n.accent, 6.f, 0, is_sel ? 2.5f : 1.2f);
    if (n.entry) {
      dl->AddTriangleFilled(ImVec2(a.x - 9.f, a.y + 7.f), ImVec2(a.x - 9.f, b.y - 7.f), ImVec2(a.x - 2.f, a.y + node_h * 0.5f),
                            panels::kPlayheadColour);
    }
    const std::string text = n.variations > 1 ? n.label + " x" + std::to_string(n.variations) : n.label;
    dl->PushClipRect(ImVec2(a.x + 4.f, a.y), ImVec2(b.x - 4.f, b.y), true);
    const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
    dl->AddText(ImVec2(a.x + std::max(6.f, 0.5f * (node_w - ts.x)), a.y + 0.5f * (node_h - ts.y)),
                IM_COL32(230, 240, 232, 255), text.c_str());
    dl->PopClipRect();
    if (ImGui::IsItemHovered() && mouse.x >= a.x && mouse.x <= b.x && mouse.y >= a.y && mouse.y <= b.y) {
      ImGui::SetTooltip("%s", n.tooltip.c_str());
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        EditorSelection s;
        s.kind = SelectionKind::kClip;
        s.clip_id = n.select_clip;
        panels::select(doc, ui, s, ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left));
      }
    }
  }
  dl->PopClipRect();
  const char* key = by_type ? "x N: a type's N variations   yellow: Effort or event"
                            : "grey: suggested from take order   yellow: made or edited by hand (labelled)";
  dl->AddText(ImVec2(p0.x + 8.f, p0.y + height - ImGui::GetFontSize() - 4.f), panels::kMutedText, key);
}

// A table filling the rest of the panel (at least 60 px), its header row kept in view.
bool begin_table(const char* id, int columns) {
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingStretchProp;
  const float h = std::max(60.f, ImGui::GetContentRegionAvail().y);
  if (!ImGui::BeginTable(id, columns, flags, ImVec2(0, h))) return false;
  ImGui::TableSetupScrollFreeze(0, 1);
  return true;
}

// One state per type: each state, its variations and the order it plays them in.
void type_states_table(EditorDocument& doc, EditorUiState& ui) {
  const StateMachine m = doc.state_machine();
  const std::vector<AcceptedClip>& clips = doc.clips();
  if (!begin_table("##type_states", 3)) return;
  ImGui::TableSetupColumn("state", ImGuiTableColumnFlags_WidthStretch, 0.8f);
  ImGui::TableSetupColumn("variations (take order)", ImGuiTableColumnFlags_WidthStretch, 1.6f);
  ImGui::TableSetupColumn("order", ImGuiTableColumnFlags_WidthFixed, 86.f);
  ImGui::TableHeadersRow();
  for (std::size_t i = 0; i < m.states.size(); ++i) {
    const StateMachineState& st = m.states[i];
    ImGui::PushID(static_cast<int>(i));
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(panels::type_colour(st.type, panels::kMutedText)), "%s",
                       st.name.c_str());
    ImGui::TableNextColumn();
    std::string names;
    for (int v : st.clips()) names += (names.empty() ? "" : ", ") + clips[static_cast<std::size_t>(v)].name;
    ImGui::TextWrapped("%s", names.c_str());
    ImGui::TableNextColumn();
    if (st.type >= 0 && st.clips().size() > 1) {
      int order = st.order == VariationOrder::kRandom ? 1 : 0;
      const char* orders[] = {"in order", "random"};
      ImGui::SetNextItemWidth(-1.f);
      if (ImGui::Combo("##order", &order, orders, 2)) {
        doc.set_type_order(st.type, order == 1 ? VariationOrder::kRandom : VariationOrder::kSequence);
      }
      panels::anchor_last_item(ui, "order:" + std::to_string(st.type));
    } else {
      ImGui::TextDisabled("-");
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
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
  if (!begin_table("##transitions", 5)) return;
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

  // The suggestion for motion types: one state per type, its clips the variations.
  bool by_type = doc.edits().state_machine.states_by_type;
  if (ImGui::Checkbox("One state per type", &by_type)) {
    doc.set_states_by_type(by_type);
    ui.status = by_type ? "One state per motion type; its clips are its variations" : "One state per clip";
  }
  anchor_last_item(ui, "states_by_type");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Clips of one motion type (eight kicks) become one state whose variations they are;\n"
                      "transitions between clips join their types' states");
  }

  // The graph takes the height its rows need (up to two thirds), the table the rest.
  const float avail = ImGui::GetContentRegionAvail().y;
  const float width = ImGui::GetContentRegionAvail().x;
  const int cols = graph_columns(width);
  const int states = by_type ? static_cast<int>(doc.state_machine().states.size()) : static_cast<int>(doc.clips().size());
  const int rows = std::max(1, (states + cols - 1) / cols);
  const float needed = 12.f + static_cast<float>(rows) * (kNodeH + kGapY) + ImGui::GetFontSize() + 6.f;
  graph(doc, ui, std::clamp(needed, 80.f, avail * 0.66f));
  if (by_type) {
    type_states_table(doc, ui);
  } else {
    transitions_table(doc, ui);
  }
  ImGui::End();
}

}  // namespace labanseg
