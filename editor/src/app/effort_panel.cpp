// The selection and its Effort: what is selected (a proposal, a clip, a heatmap span), the
// clip's name (editable; renaming a clip of a motion type offers to name the type) and bounds,
// its motion type ("accept all of this type" on a proposal), and the four Effort factors as
// bars split into the indulging, neutral and condensing outputs, the winning element named.
#include <algorithm>
#include <cctype>
#include <cstring>

#include "panel_common.h"

namespace labanseg {
namespace {

constexpr ImU32 kIndulging = IM_COL32(64, 182, 168, 255);
constexpr ImU32 kNeutral = IM_COL32(120, 122, 130, 255);
constexpr ImU32 kCondensing = IM_COL32(226, 160, 52, 255);

std::string capitalised(const char* s) {
  std::string out = s;
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

// One line per factor: its name, the indulging element, a bar split into the three outputs
// (the winner opaque), the condensing element. The winning element's name is coloured when the
// prediction is confident (the winner exceeds the sum of the other two), else marked '?'.
void effort_bars(const std::array<float, 12>& e) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 colours[3] = {kIndulging, kNeutral, kCondensing};
  const float name_w = 58.f, element_w = 78.f;
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    const float* o = &e[static_cast<std::size_t>(3 * f)];
    const float sum = std::max(1e-6f, o[0] + o[1] + o[2]);
    int w = 0;
    for (int k = 1; k < 3; ++k) w = o[k] > o[w] ? k : w;
    const bool confident = o[w] > (o[0] + o[1] + o[2] - o[w]);
    auto element = [&](int k) {
      const std::string n = capitalised(effort_element_name(factor, k));
      if (k != w) return ImGui::TextDisabled("%s", n.c_str());
      if (!confident) return ImGui::Text("%s?", n.c_str());
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colours[k]), "%s", n.c_str());
    };
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(capitalised(effort_factor_name(factor)).c_str());
    ImGui::SameLine(name_w);
    element(0);
    ImGui::SameLine(name_w + element_w);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float width = std::max(60.f, ImGui::GetContentRegionAvail().x - element_w);
    const float h = ImGui::GetFrameHeight();
    float x = p.x;
    for (int k = 0; k < 3; ++k) {
      const float seg = width * o[k] / sum;
      dl->AddRectFilled(ImVec2(x, p.y + 1.f), ImVec2(x + seg, p.y + h - 1.f),
                        k == w ? colours[k] : panels::with_alpha(colours[k], 0.35f));
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", o[k]);
      const ImVec2 ts = ImGui::CalcTextSize(buf);
      if (seg > ts.x + 6.f) {
        dl->AddText(ImVec2(x + 0.5f * (seg - ts.x), p.y + 0.5f * (h - ts.y)),
                    k == w ? IM_COL32(15, 15, 18, 255) : IM_COL32(230, 230, 235, 200), buf);
      }
      x += seg;
    }
    ImGui::Dummy(ImVec2(width, h));
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("%s: %s %.3f | neutral %.3f | %s %.3f%s", effort_factor_name(factor),
                        effort_element_name(factor, 0), o[0], o[1], effort_element_name(factor, 2), o[2],
                        confident ? "" : "\nnot confident: the winner does not exceed the other two together");
    }
    ImGui::SameLine();
    element(2);
  }
  ImGui::TextDisabled("indulging | neutral | condensing;  ? = not confident");
}

// A typed clip's type: its colour and name, which variation it is, and, after a rename, the
// offer to give the type the clip's new name.
void clip_type_line(EditorDocument& doc, EditorUiState& ui, const AcceptedClip& clip) {
  const int count = doc.type_clip_count(clip.type);
  const int variation = doc.export_clips()[static_cast<std::size_t>(doc.clip_index(clip.id))].variation;
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(panels::type_colour(clip.type, panels::kMutedText)), "%s",
                     doc.type_name(clip.type).c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("variation %d of %d", variation + 1, count);
  if (ui.type_name_offer != clip.type) return;
  const std::string offer = "Name the type \"" + ui.type_name_offer_name + "\"";
  if (ImGui::SmallButton(offer.c_str())) {
    if (doc.name_type(clip.type, ui.type_name_offer_name)) {
      ui.status = "Named the type " + ui.type_name_offer_name + " and its unnamed clips after it";
    }
    ui.type_name_offer = -1;
  }
  panels::anchor_last_item(ui, "name_type");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Names the motion type (its state) and its clips that have no name of their own");
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("No")) ui.type_name_offer = -1;
}

}  // namespace

void draw_effort_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kEffortWindow, ui, 0.72f, 0.39f, 1.f, 0.66f)) {
    ImGui::End();
    return;
  }
  const LoadedTake* take = doc.take();
  const SelectedSpan s = take ? selected_span(doc, ui) : SelectedSpan{};
  if (!s.valid) {
    empty_message("Select a proposal or a clip on the timeline (or a cell of the heatmap) to see its Effort.");
    ImGui::End();
    return;
  }
  const double fps = take->tracks.fps;
  if (s.clip != nullptr) {
    if (ui.clip_name_buffer_id != s.clip->id) {
      ui.clip_name_buffer.fill('\0');
      std::strncpy(ui.clip_name_buffer.data(), s.clip->name.c_str(), ui.clip_name_buffer.size() - 1);
      ui.clip_name_buffer_id = s.clip->id;
    }
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Clip");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::min(220.f, ImGui::GetContentRegionAvail().x - 60.f));
    const bool enter = ImGui::InputText("##clip_name", ui.clip_name_buffer.data(), ui.clip_name_buffer.size(),
                                        ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    anchor_last_item(ui, "clip_name");
    if (enter || ImGui::IsItemDeactivatedAfterEdit()) {
      const int id = s.clip->id;
      const std::string old = s.clip->name;
      if (doc.rename_clip(id, ui.clip_name_buffer.data())) {
        ui.status = "Renamed " + old + " to " + doc.clip(id)->name;
        offer_type_name(doc, ui, id);
      } else if (old != ui.clip_name_buffer.data()) {
        ui.status = "A clip name must be non-empty and unique";
      }
      ui.clip_name_buffer_id = 0;  // reload from the document
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The state and glTF animation name; Enter to apply");
    ImGui::SameLine();
    if (ImGui::SmallButton("Delete")) {
      doc.remove_clip(s.clip->id);
      ui.selection = EditorSelection{};
      ImGui::End();
      return;
    }
    ImGui::TextDisabled("%s, %s", s.clip->method.c_str(), row_label(s.clip->limb));
    if (s.clip->type >= 0) clip_type_line(doc, ui, *s.clip);
  } else if (s.proposal != nullptr) {
    ImGui::Text("Proposal #%d", ui.selection.index + 1);
    ImGui::SameLine();
    ImGui::TextDisabled("%s, %s, confidence %.2f", ui.selection.method.c_str(), row_label(ui.selection.limb),
                        s.proposal->confidence);
    const bool rejected = doc.is_rejected(ui.selection.method, ui.selection.limb, *s.proposal);
    if (ImGui::SmallButton("Accept (A)")) {
      if (const int id = doc.accept_proposal(ui.selection.method, ui.selection.limb, ui.selection.index)) {
        EditorSelection c;
        c.kind = SelectionKind::kClip;
        c.clip_id = id;
        ui.selection = c;
        ImGui::End();
        return;
      }
    }
    if (s.proposal->type >= 0) {
      ImGui::SameLine();
      const int n = static_cast<int>(doc.proposals_of_type(ui.selection.method, ui.selection.limb, ui.selection.index).size());
      const std::string label = "Accept all of this type (" + std::to_string(n) + ")";
      if (n == 0) ImGui::BeginDisabled();
      const bool all = ImGui::SmallButton(label.c_str());
      if (n == 0) ImGui::EndDisabled();
      anchor_last_item(ui, "accept_type");
      if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
        ImGui::SetTooltip("Shift+A: accepts the proposals of this row with the same motion type that are not\n"
                          "rejected and do not overlap a clip, as clips of one type (one undo step)");
      }
      if (all && accept_all_of_type(doc, ui) > 0) {
        ImGui::End();
        return;
      }
    }
    ImGui::SameLine();
    if (rejected ? ImGui::SmallButton("Restore") : ImGui::SmallButton("Reject (R)")) {
      if (rejected) {
        doc.unreject_proposal(ui.selection.method, ui.selection.limb, ui.selection.index);
      } else {
        doc.reject_proposal(ui.selection.method, ui.selection.limb, ui.selection.index);
      }
    }
    if (rejected) {
      ImGui::SameLine();
      ImGui::TextDisabled("rejected");
    }
    if (s.proposal->type >= 0) {
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(type_colour(s.proposal->type, kMutedText)),
                         "motion type %d", s.proposal->type);
      ImGui::SameLine();
      ImGui::TextDisabled("similarity to its centre %.2f", s.proposal->type_similarity);
    }
  } else {
    ImGui::TextUnformatted("Heatmap span");
    ImGui::SameLine();
    if (ImGui::SmallButton("Accept as clip (A)")) {
      if (const int id = doc.add_clip(s.start30, s.end30)) {
        EditorSelection c;
        c.kind = SelectionKind::kClip;
        c.clip_id = id;
        ui.selection = c;
      }
    }
  }
  ImGui::Text("%.2f - %.2f s  (%.2f s)   native frames %d - %d", s.start30 / fps, s.end30 / fps,
              (s.end30 - s.start30) / fps, take->native_frame(s.start30) + 1, take->native_frame(s.end30) + 1);
  ImGui::Separator();
  if (s.has_effort && s.effort != nullptr) {
    const ImVec2 top = ImGui::GetCursorScreenPos();
    effort_bars(*s.effort);
    anchor_rect(ui, "effort_bars", top, ImVec2(top.x + ImGui::GetContentRegionAvail().x, ImGui::GetCursorScreenPos().y));
  } else {
    const char* why = s.clip != nullptr || s.proposal != nullptr
                          ? "No Effort for this span: only the LMA methods (lma, lma-paper) classify Effort. "
                            "Accept a proposal of an LMA method to keep its Effort with the clip."
                          : "No Effort for a span picked in the heatmap.";
    ImGui::PushStyleColor(ImGuiCol_Text, kMutedText);
    ImGui::TextWrapped("%s", why);
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

}  // namespace labanseg
