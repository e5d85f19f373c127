#include "ui_driver.h"

#include <doctest/doctest.h>
#include <imgui.h>

namespace labanseg::test {

void UiDriver::run_frame() {
  app_.frame([this](ImGuiIO& io) {
    io.MousePos = ImVec2(x_, y_);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = down_[b];
    for (bool& k : io.KeysDown) k = false;
    for (int k : keys_) io.KeysDown[k] = true;
    io.KeyCtrl = ctrl_;
    io.KeyShift = shift_;
    io.KeyAlt = false;
    io.KeySuper = false;
    for (char c : chars_) io.AddInputCharacter(static_cast<unsigned int>(static_cast<unsigned char>(c)));
    chars_.clear();
  });
}

void UiDriver::frames(int n) {
  for (int i = 0; i < n; ++i) run_frame();
}

void UiDriver::move(float x, float y, int n) {
  x_ = x;
  y_ = y;
  frames(n);
}

void UiDriver::click(float x, float y, int button) {
  move(x, y, 2);
  down_[button] = true;
  frames(1);
  down_[button] = false;
  frames(2);
}

void UiDriver::double_click(float x, float y) {
  move(x, y, 2);
  for (int i = 0; i < 2; ++i) {
    down_[0] = true;
    frames(1);
    down_[0] = false;
    frames(1);
  }
  frames(1);
}

void UiDriver::drag(float x0, float y0, float x1, float y1, int steps, int button) {
  move(x0, y0, 2);
  down_[button] = true;
  frames(1);
  for (int i = 1; i <= steps; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(steps);
    x_ = x0 + (x1 - x0) * t;
    y_ = y0 + (y1 - y0) * t;
    frames(1);
  }
  down_[button] = false;
  frames(2);
}

void UiDriver::raw_key(int index, bool ctrl, bool shift) {
  ctrl_ = ctrl;
  shift_ = shift;
  frames(1);
  keys_ = {index};
  frames(1);
  keys_.clear();
  frames(1);
  ctrl_ = shift_ = false;
  frames(1);
}

void UiDriver::key(int imgui_key, bool ctrl, bool shift) {
  raw_key(ImGui::GetIO().KeyMap[imgui_key], ctrl, shift);
}

void UiDriver::type(const std::string& text) {
  chars_ = text;
  frames(2);
}

bool UiDriver::has(const std::string& anchor) const { return app_.ui().anchors.count(anchor) != 0; }

ScreenRect UiDriver::at(const std::string& anchor) const {
  const auto it = app_.ui().anchors.find(anchor);
  if (it == app_.ui().anchors.end()) {
    FAIL("the panels recorded no anchor '" << anchor << "'");
    return {};
  }
  return it->second;
}

}  // namespace labanseg::test
