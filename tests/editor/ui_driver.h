// Drives a labanseg EditorApp the way a user would, by feeding Dear ImGui input for a few
// frames at a time: mouse moves, clicks, drags, keys, typed text. Positions come from the
// anchors the panels record (EditorUiState::anchors).
#pragma once

#include <string>
#include <vector>

#include "editor_app.h"

namespace labanseg::test {

class UiDriver {
 public:
  explicit UiDriver(EditorApp& app) : app_(app) {}

  // Runs `n` frames with the current input state (mouse position and buttons held).
  void frames(int n = 1);
  void move(float x, float y, int frames = 1);
  void click(float x, float y, int button = 0);
  void double_click(float x, float y);
  void drag(float x0, float y0, float x1, float y1, int steps = 8, int button = 0);
  // Presses and releases an ImGui named key (ImGuiKey_Space, ImGuiKey_Enter, ...).
  void key(int imgui_key, bool ctrl = false, bool shift = false);
  // Presses and releases a raw backend key index (GLFW_KEY_S), e.g. for Ctrl+S.
  void raw_key(int index, bool ctrl = false, bool shift = false);
  // Types characters (as a keyboard's text input would).
  void type(const std::string& text);

  bool has(const std::string& anchor) const;
  // The anchor's rectangle; fails the test when the panels did not record it.
  ScreenRect at(const std::string& anchor) const;
  void click(const std::string& anchor) {
    const ScreenRect r = at(anchor);
    click(r.cx(), r.cy());
  }

 private:
  void run_frame();

  EditorApp& app_;
  float x_ = -1000.f, y_ = -1000.f;
  bool down_[3] = {false, false, false};
  std::vector<int> keys_;        // raw indices held down for the next frame
  bool ctrl_ = false, shift_ = false;
  std::string chars_;
};

}  // namespace labanseg::test
