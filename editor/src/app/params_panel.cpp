// The parameters panel: method, arms, search mode and the method's thresholds (its
// ParamSpecs), with the background job's progress. Every change bumps the document's
// parameter generation; update_editor() re-segments off the UI thread.
#include <algorithm>
#include <cstdio>
#include <map>

#include "panel_common.h"

namespace labanseg {
namespace {

struct MethodInfo {
  std::string description;
  std::vector<ParamSpec> specs;
};

const MethodInfo& method_info(const std::string& name) {
  static std::map<std::string, MethodInfo> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    MethodInfo info;
    if (const auto m = make_method(name)) {
      info.description = m->description();
      info.specs = m->params();
    }
    it = cache.emplace(name, std::move(info)).first;
  }
  return it->second;
}

double value_of(const EditorDocument& doc, const std::string& method, const ParamSpec& spec) {
  const MethodParams& p = doc.method_params(method);
  const auto it = p.find(spec.name);
  return it == p.end() ? spec.default_value : it->second;
}

const ParamSpec* find_spec(const MethodInfo& info, const char* name) {
  for (const ParamSpec& s : info.specs) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

// A choice parameter as radio buttons; `values` and `labels` pair up.
void choice(EditorDocument& doc, const std::string& method, const ParamSpec& spec, const char* label,
            std::initializer_list<std::pair<double, const char*>> options, bool enabled = true) {
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label);
  ImGui::SameLine(92.f);
  const double v = value_of(doc, method, spec);
  int k = 0;
  for (const auto& [value, name] : options) {
    if (k++ > 0) ImGui::SameLine();
    const bool disabled = !enabled && value != spec.default_value;
    if (disabled) ImGui::BeginDisabled();
    if (ImGui::RadioButton(name, v == value)) doc.set_method_param(method, spec.name, value);
    if (disabled) ImGui::EndDisabled();
  }
  if (!spec.help.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", spec.help.c_str());
}

}  // namespace

void draw_params_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kParamsWindow, ui, 0.72f, 0.f, 1.f, 0.39f)) {
    ImGui::End();
    return;
  }
  const std::string method = doc.current_method();
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Method");
  ImGui::SameLine(92.f);
  ImGui::SetNextItemWidth(-1.f);
  const bool combo_open = ImGui::BeginCombo("##method", method.c_str());
  if (!combo_open) anchor_last_item(ui, "method_combo");  // (while open, the last item is the popup's)
  if (combo_open) {
    for (const std::string& name : method_names()) {
      const bool needs_model = method_needs_effort_model(name) && ui.effort_model == nullptr;
      const ImGuiSelectableFlags flags = needs_model ? ImGuiSelectableFlags_Disabled : 0;
      const std::string label = needs_model ? name + "  (needs an Effort model)" : name;
      if (ImGui::Selectable(label.c_str(), name == method, flags)) doc.set_current_method(name);
      anchor_last_item(ui, "method:" + name);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", method_info(name).description.c_str());
    }
    ImGui::EndCombo();
  }
  const MethodInfo& info = method_info(method);
  ImGui::PushStyleColor(ImGuiCol_Text, kMutedText);
  ImGui::TextWrapped("%s", info.description.c_str());
  ImGui::PopStyleColor();
  if (ui.effort_model == nullptr) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(230, 180, 90, 255));
    ImGui::TextWrapped("LMA methods disabled: no Effort model loaded (hover for details).");
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", ui.effort_model_message.c_str());
  }
  ImGui::Separator();

  if (const ParamSpec* arm = find_spec(info, "arm")) {
    choice(doc, method, *arm, "Arm", {{0.0, "both"}, {1.0, "right"}, {2.0, "left"}});
  }
  if (const ParamSpec* limbs = find_spec(info, "limbs")) {
    const bool legs = doc.take() != nullptr && doc.take()->tracks.legs_mapped;
    choice(doc, method, *limbs, "Limbs", {{2.0, "arms"}, {4.0, "arms + legs"}}, legs);
  }
  if (const ParamSpec* dense = find_spec(info, "dense")) {
    choice(doc, method, *dense, "Search", {{0.0, "pruned"}, {1.0, "dense"}});
  }
  for (const ParamSpec& spec : info.specs) {
    if (spec.name == "arm" || spec.name == "limbs" || spec.name == "dense") continue;
    double v = value_of(doc, method, spec);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(spec.name.c_str());
    if (!spec.help.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", spec.help.c_str());
    ImGui::SameLine(std::min(180.f, ImGui::GetContentRegionAvail().x * 0.45f));
    ImGui::SetNextItemWidth(-1.f);
    const std::string id = "##" + spec.name;
    char format[64];
    std::snprintf(format, sizeof format, "%%.3g %s", spec.unit.size() < 24 ? spec.unit.c_str() : "");
    const double lo = spec.min_value, hi = spec.max_value;
    if (ImGui::SliderScalar(id.c_str(), ImGuiDataType_Double, &v, &lo, &hi, format)) {
      doc.set_method_param(method, spec.name, std::clamp(v, lo, hi));
    }
    anchor_last_item(ui, "param:" + spec.name);
    if (!spec.help.empty() && ImGui::IsItemHovered()) {
      ImGui::SetTooltip("%s\n[%g, %g] %s, default %g", spec.help.c_str(), lo, hi, spec.unit.c_str(),
                        spec.default_value);
    }
  }
  if (ImGui::SmallButton("Reset to defaults")) {
    for (const ParamSpec& spec : info.specs) doc.set_method_param(method, spec.name, spec.default_value);
  }
  ImGui::Separator();
  if (ui.job_running) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "segmenting: %s", ui.job_stage.c_str());
    ImGui::ProgressBar(ui.job_progress, ImVec2(-1.f, 0.f), overlay);
  } else if (!ui.job_error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(240, 110, 100, 255));
    ImGui::TextWrapped("%s", ui.job_error.c_str());
    ImGui::PopStyleColor();
  } else if (const ProposalSet* set = doc.proposals(method)) {
    const ProposalRow* merged = set->row(kRowMerged);
    ImGui::TextDisabled("%d proposals (both arms) in %.1f ms", merged ? static_cast<int>(merged->segments.size()) : 0,
                        set->compute_ms);
    if (ui.last_latency_ms > 0.0) {
      ImGui::SameLine();
      ImGui::TextDisabled("  change to update %.0f ms", ui.last_latency_ms);
    }
  }
  ImGui::End();
}

}  // namespace labanseg
