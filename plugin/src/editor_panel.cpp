// EditorPanel (labanseg/editor_panel.h): the editor's panels inside a host's ImGui frame.
#include "labanseg/editor_panel.h"

#include <imgui.h>

#include <exception>
#include <utility>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "skeleton_renderer.h"  // make_gl_editor_renderer (editor/src/app)

namespace labanseg {

namespace {

// Where each panel goes in the region, as fractions (x0, y0, x1, y1): the standalone editor's
// arrangement (viewport and heatmap on top, timeline below, the inspectors on the right), with
// a wider viewport, since a host region is usually narrower than the editor's whole window.
struct PanelPlace {
  void (*draw)(EditorDocument&, EditorUiState&);
  const char* title;
  float x0, y0, x1, y1;
};
constexpr PanelPlace kPlaces[] = {
    {&draw_viewport_panel, kViewportWindow, 0.f, 0.f, 0.52f, 0.6f},
    {&draw_heatmap_panel, kHeatmapWindow, 0.52f, 0.f, 0.73f, 0.6f},
    {&draw_params_panel, kParamsWindow, 0.73f, 0.f, 1.f, 0.39f},
    {&draw_effort_panel, kEffortWindow, 0.73f, 0.39f, 1.f, 0.66f},
    {&draw_state_machine_panel, kStateMachineWindow, 0.73f, 0.66f, 1.f, 1.f},
    {&draw_timeline_panel, kTimelineWindow, 0.f, 0.6f, 0.73f, 1.f},
};

// Restores the host's current ImGui context on scope exit.
class ContextScope {
 public:
  explicit ContextScope(ImGuiContext* context) : previous_(ImGui::GetCurrentContext()) {
    if (context != nullptr) ImGui::SetCurrentContext(context);
  }
  ~ContextScope() { ImGui::SetCurrentContext(previous_); }
  ContextScope(const ContextScope&) = delete;
  ContextScope& operator=(const ContextScope&) = delete;

 private:
  ImGuiContext* previous_;
};

}  // namespace

EditorPanel::EditorPanel(const EditorPanelOptions& options)
    : options_(options), jobs_(std::make_unique<SegmentationJobs>()) {
  if (options_.gl_renderer) renderer_ = make_gl_editor_renderer();
  ui_.renderer = renderer_.get();
  ui_.auto_layout = false;  // the host places the panels (draw's region)
  ui_.effort_model_message = "no Effort model loaded (EditorPanel::load_effort_model)";
}

EditorPanel::~EditorPanel() {
  jobs_.reset();  // joins the worker before anything it reads goes
  renderer_.reset();
}

void EditorPanel::set_effort_model(std::shared_ptr<const EffortModel> model,
                                   const std::string& description) {
  ui_.effort_model = std::move(model);
  ui_.effort_model_message = description;
  ui_.requested_take = nullptr;  // re-run the current method with the new model
}

bool EditorPanel::load_effort_model(const std::string& path) {
  try {
    auto model = std::make_shared<EffortModel>(read_effort_model_file(path));
    std::string message;
    if (model->check_feature_bank(&message) != Status::kOk) {
      set_effort_model(nullptr, path + ": " + message);
      return false;
    }
    set_effort_model(std::move(model), path);
    return true;
  } catch (const std::exception& e) {
    set_effort_model(nullptr, e.what());
    return false;
  }
}

void EditorPanel::draw(EditorDocument& doc, double dt_s, const PanelRegion& region,
                       ImGuiContext* context) {
  const ContextScope scope(context);
  update_editor(doc, ui_, *jobs_, dt_s);

  float x = region.x, y = region.y, w = region.width, h = region.height;
  if (w <= 0.f || h <= 0.f) {
    const ImGuiViewport* main = ImGui::GetMainViewport();
    x = main->WorkPos.x;
    y = main->WorkPos.y;
    w = main->WorkSize.x;
    h = main->WorkSize.y;
  }
  ui_.anchors.clear();
  handle_editor_shortcuts(doc, ui_);
  const ImGuiCond cond = options_.tiled ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
  for (const PanelPlace& p : kPlaces) {
    const ImVec2 p0(x + static_cast<float>(static_cast<int>(p.x0 * w)),
                    y + static_cast<float>(static_cast<int>(p.y0 * h)));
    const ImVec2 p1(x + static_cast<float>(static_cast<int>(p.x1 * w)),
                    y + static_cast<float>(static_cast<int>(p.y1 * h)));
    ImGui::SetNextWindowPos(p0, cond);
    ImGui::SetNextWindowSize(ImVec2(p1.x - p0.x, p1.y - p0.y), cond);
    p.draw(doc, ui_);
  }
}

void EditorPanel::reset_view() {
  EditorUiState fresh;
  fresh.renderer = ui_.renderer;
  fresh.effort_model = ui_.effort_model;
  fresh.effort_model_message = ui_.effort_model_message;
  fresh.auto_layout = false;
  ui_ = std::move(fresh);
}

bool EditorPanel::wait_idle(double timeout_s) {
  return jobs_->wait_idle(timeout_s);
}

}  // namespace labanseg
