// The embeddable labanseg editor panel (issue 10; docs/plugin.md): the labanseg-editor panels
// (viewport, timeline, heatmap, Effort, parameters, state machine; labanseg/editor_panels.h)
// drawn into a host's Dear ImGui (1.86) frame. The host owns the window, the GL context, the
// ImGui context and the frame loop; it owns the EditorDocument too and passes it in each frame.
//
//   labanseg::EditorPanel panel;                       // after the host's GL context is current
//   panel.load_effort_model("assets/models/effort.lsm");
//   labanseg::EditorDocument doc;  doc.reset(labanseg::load_take_for_editor("take.bvh"));
//   every frame, between ImGui::NewFrame() and ImGui::Render():
//     panel.draw(doc, dt_s);                           // or draw(doc, dt_s, region)
//
// What it needs from the host: Dear ImGui 1.86 linked once into the host (this is a static
// library that calls the host's ImGui, so panel and host share one context and one allocator;
// `draw` makes `context` current when one is given and restores the previous one); for the 3D
// viewport and the heatmap image, a current OpenGL 3.3 core context at construction, at each
// draw and at destruction (EditorPanelOptions::gl_renderer; without it those two panels say so
// and the rest works). The host's ImGui style and fonts are used as they are.
// What it does not do: it opens no window, owns no document, installs no ImGui backend, keeps
// no global state; it does not save projects or export (the host calls EditorDocument's
// save_project() and gltf_writer.h, as labanseg-editor does). Window titles are the panels'
// constants (kViewportWindow = "Viewport", ...): a host window with one of those titles would
// be merged with the panel's.
//
// Threads: draw() runs on the host's UI thread. Re-segmentation after a parameter change runs
// on the panel's own worker thread (SegmentationJobs); draw() never blocks on it.
//
// Library: labanseg_editor_panel (labanseg::editor_panel in this build tree; static, links the
// editor's panels, labanseg::authoring and imgui). Not part of the installed package.
#pragma once

#include <memory>
#include <string>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/editor_panels.h"
#include "labanseg/runtime/effort_model.h"

struct ImGuiContext;

namespace labanseg {

struct EditorPanelOptions {
  // Draw the viewport and the heatmap image with the editor's OpenGL 3.3 core renderer (needs a
  // current GL 3.3 core context whose entry points libGL exports, as Mesa's does).
  bool gl_renderer = true;
  // Tiled: the panels are placed in the region every frame (not movable). Floating: placed
  // there on first use, then the user moves and resizes them as any host window.
  bool tiled = true;
};

// A screen region (ImGui screen coordinates, pixels) the panels are laid out in; an empty
// region (width or height <= 0) means the host's whole main viewport.
struct PanelRegion {
  float x = 0.f, y = 0.f, width = 0.f, height = 0.f;
};

class EditorPanel {
 public:
  explicit EditorPanel(const EditorPanelOptions& options = {});
  ~EditorPanel();  // stops the worker; needs the GL context current when gl_renderer is set
  EditorPanel(const EditorPanel&) = delete;
  EditorPanel& operator=(const EditorPanel&) = delete;

  // The Effort model the LMA methods use (shared, immutable). Without one the LMA methods are
  // disabled with `description` as the reason shown.
  void set_effort_model(std::shared_ptr<const EffortModel> model, const std::string& description);
  // Reads a model file; false (the reason shown in the Parameters panel and returned by
  // effort_model_message()) when it cannot be read or was built for another feature bank.
  bool load_effort_model(const std::string& path);
  const std::string& effort_model_message() const { return ui_.effort_model_message; }

  // One frame of the panels for `doc`, inside the host's ImGui frame: applies finished
  // segmentation jobs, starts new ones, advances playback by `dt_s` seconds, handles the
  // editor's shortcuts and draws every panel into `region`. `context`: the host's ImGui
  // context (nullptr: the current one). Never blocks.
  void draw(EditorDocument& doc, double dt_s, const PanelRegion& region = {},
            ImGuiContext* context = nullptr);

  // Forget the view (playhead, selection, camera, timeline zoom) after the host replaced the
  // document's take; the model and renderer stay.
  void reset_view();
  // Blocks until the worker is idle (tests, screenshots); false after `timeout_s` seconds.
  bool wait_idle(double timeout_s);

  // The panels' UI state (playhead, selection, status line, anchors of what was drawn).
  EditorUiState& ui() { return ui_; }
  const EditorUiState& ui() const { return ui_; }

 private:
  EditorPanelOptions options_;
  std::unique_ptr<EditorRenderer> renderer_;
  EditorUiState ui_;
  std::unique_ptr<SegmentationJobs> jobs_;
};

}  // namespace labanseg
