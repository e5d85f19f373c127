#include "file_browser.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

#include <imgui.h>

namespace labanseg {

namespace fs = std::filesystem;

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

void FileBrowser::open(Mode mode, const std::string& title, const std::string& purpose,
                       std::vector<std::string> extensions, const std::string& folder,
                       const std::string& file_name) {
  mode_ = mode;
  title_ = title;
  purpose_ = purpose;
  extensions_ = std::move(extensions);
  open_ = true;
  just_opened_ = true;
  name_.fill('\0');
  std::strncpy(name_.data(), file_name.c_str(), name_.size() - 1);
  std::error_code ec;
  list(folder.empty() ? fs::current_path(ec).string() : folder);
}

void FileBrowser::list(const std::string& folder) {
  entries_.clear();
  selected_ = -1;
  error_.clear();
  std::error_code ec;
  folder_ = fs::absolute(folder, ec).lexically_normal().string();
  for (fs::directory_iterator it(folder_, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code e2;
    const bool is_dir = it->is_directory(e2);
    if (!is_dir && !extensions_.empty()) {
      const std::string ext = lower(it->path().extension().string());
      if (std::find(extensions_.begin(), extensions_.end(), ext) == extensions_.end()) continue;
    }
    entries_.push_back({name, is_dir});
  }
  if (ec) error_ = "cannot list " + folder_ + ": " + ec.message();
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    if (a.folder != b.folder) return a.folder;
    return lower(a.name) < lower(b.name);
  });
}

bool FileBrowser::draw(std::string& out) {
  if (!open_) return false;
  if (just_opened_) {
    ImGui::OpenPopup(title_.c_str());
    just_opened_ = false;
  }
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(std::min(720.f, display.x - 40.f), std::min(480.f, display.y - 40.f)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool chosen = false;
  bool keep = true;
  if (ImGui::BeginPopupModal(title_.c_str(), &keep)) {
    if (ImGui::Button("Up")) list(fs::path(folder_).parent_path().string());
    ImGui::SameLine();
    ImGui::TextUnformatted(folder_.c_str());
    if (!extensions_.empty()) {
      std::string filter;
      for (const std::string& e : extensions_) filter += (filter.empty() ? "" : " ") + e;
      ImGui::TextDisabled("showing %s", filter.c_str());
    }
    const float footer = ImGui::GetFrameHeightWithSpacing() * 2.f + 8.f;
    ImGui::BeginChild("##entries", ImVec2(0, -footer), true);
    std::string enter;
    for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
      const Entry& e = entries_[static_cast<std::size_t>(i)];
      const std::string label = e.folder ? "[" + e.name + "]" : e.name;
      if (ImGui::Selectable(label.c_str(), selected_ == i, ImGuiSelectableFlags_AllowDoubleClick)) {
        selected_ = i;
        if (!e.folder) {
          name_.fill('\0');
          std::strncpy(name_.data(), e.name.c_str(), name_.size() - 1);
        }
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
          if (e.folder) enter = e.name;
          else chosen = true;
        }
      }
    }
    ImGui::EndChild();
    if (!enter.empty()) list((fs::path(folder_) / enter).string());
    if (!error_.empty()) ImGui::TextColored(ImVec4(1.f, 0.45f, 0.4f, 1.f), "%s", error_.c_str());
    ImGui::SetNextItemWidth(-170.f);
    if (ImGui::InputText("##name", name_.data(), name_.size(), ImGuiInputTextFlags_EnterReturnsTrue)) chosen = true;
    ImGui::SameLine();
    if (ImGui::Button(mode_ == Mode::kOpen ? "Open" : "Save", ImVec2(74, 0))) chosen = true;
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(74, 0))) keep = false;
    if (chosen && name_[0] != '\0') {
      const fs::path p = fs::path(name_.data()).is_absolute() ? fs::path(name_.data()) : fs::path(folder_) / name_.data();
      std::error_code ec;
      if (fs::is_directory(p, ec)) {
        list(p.string());
        name_.fill('\0');
        chosen = false;
      } else {
        out = p.lexically_normal().string();
        keep = false;
      }
    } else {
      chosen = false;
    }
    if (!keep) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (!keep) open_ = false;
  return chosen;
}

}  // namespace labanseg
